#pragma once
// Validation of a cage: closed, 2-manifold, consistently oriented triangle mesh
// enclosing the model. Used by `cagedeform check`, by every cage load, and by
// the editor's messages.
#include <string>
#include <vector>

#include "core/control.hpp"
#include "core/mesh.hpp"

namespace cd {

struct CageReport {
  int boundary_edges = 0;
  int non_manifold_edges = 0;
  int non_manifold_vertices = 0;
  int inconsistent_edges = 0;  // edges whose two faces traverse it in the same direction
  bool inward = false;         // closed, consistent, but enclosing negative volume
  int degenerate_triangles = 0;
  int duplicate_vertices = 0;  // vertices at the same position as an earlier one
  int unused_vertices = 0;
  int outside_vertices = -1;   // mesh vertices outside the cage; -1: not computed
  int quads = 0;               // quads among the cage's faces as drawn
  int split_polygons = 0;      // faces of more than four sides, fan-triangulated on load
  double max_nonplanarity = 0; // over the quads: largest corner distance from the best plane / quad size
  std::vector<std::string> errors;    // one line each; any error makes the cage unusable
  std::vector<std::string> warnings;  // one line each
  bool ok() const { return errors.empty(); }
};

// Checks the cage (V #C by 3, F #T by 3). When mesh is given, also counts mesh
// vertices outside the cage (generalized winding number < 1/2). name is the
// file name used in the lines.
CageReport check_cage(const MatrixX3d& V, const MatrixX3i& F, const std::string& name,
                      const Mesh* mesh = nullptr);

// Adds the findings on the cage's polygons (#P by 4, -1 in the last column of
// a triangle) to r: the quad count, and a warning naming the quads whose
// corners are farther than 1% of the quad's size from their best-fit plane
// (not an error: quad methods are bilinear on them, triangle methods split them).
void check_polygons(const MatrixX3d& V, const MatrixX4i& polygons, const std::string& name,
                    CageReport& r);

// The faces of a mesh as its file drew them (#P by 4, -1 in the last column
// of a triangle): triangles and quads; faces of more than four sides are
// fanned into triangles and counted in split. A mesh without a layout gives
// its triangles.
MatrixX4i mesh_polygons(const Mesh& mesh, int* split = nullptr);

// The edges of the cage's faces as drawn (each once, a < b): quad
// diagonals are not edges.
std::vector<std::pair<int, int>> polygon_edges(const Control& c);

// Loads a cage file as a Control: keeps triangles and quads (faces of more
// than four sides are fan-triangulated, with a warning saying how many),
// triangulates for the triangle methods, validates, and reorients an
// inward cage (adding a warning). Throws InvalidInput with the first error
// line when the cage is unusable. warnings receives the report's warnings;
// when mesh is given they include the count of its vertices outside the cage.
Control load_cage(const std::string& path, std::vector<std::string>* warnings = nullptr,
                  const Mesh* mesh = nullptr);
// Same for a cage already in memory.
Control make_cage(const Mesh& cage_mesh, std::vector<std::string>* warnings = nullptr,
                  const Mesh* mesh = nullptr);

// A closed outward box cage from min to max, each face split into n by n
// quads (kept as polygons; faces holds their two triangles each).
Control make_box_cage(const Eigen::Vector3d& min, const Eigen::Vector3d& max, int n);

// A closed outward cage shaped like an ellipsoid (a UV sphere of slices x
// stacks bands: slices*(stacks-1)+2 vertices, 2*slices*(stacks-1) triangles)
// around the bounding box of V, large enough that the polyhedron, not only the
// smooth ellipsoid, contains the box grown by padding (fraction of its diagonal).
Control make_ellipsoid_cage(const MatrixX3d& V, int slices = 16, int stacks = 9,
                            double padding = 0.05);

}  // namespace cd
