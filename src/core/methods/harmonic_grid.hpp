#pragma once
// The grid and the boundary of harmonic coordinates (harmonic.hpp): where the
// cells sit, where the lines joining neighbouring cell centres cross the cage
// (the boundary conditions sit at those crossings), and which mesh vertices
// lie outside the cage. Internal to the harmonic method.
#include <array>
#include <cstdint>
#include <vector>

#include "core/progress.hpp"
#include "core/types.hpp"

namespace cd::harmonic_detail {

// A box of cells of width h; the centre of cell (i, j, k) is
// origin + h (i + 1/2, j + 1/2, k + 1/2). Cell (i, j, k) has the linear id
// i + dims[0] (j + dims[1] k); its neighbour in direction q (0..5: -x, +x,
// -y, +y, -z, +z) is one cell along that axis.
struct GridLayout {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  double h = 0;
  std::array<int, 3> dims{};
  std::int64_t cells() const { return static_cast<std::int64_t>(dims[0]) * dims[1] * dims[2]; }
  std::int64_t id(int i, int j, int k) const {
    return i + static_cast<std::int64_t>(dims[0]) * (j + static_cast<std::int64_t>(dims[1]) * k);
  }
};

// The cells Blender's Mesh Deform uses at precision p for n = 2^p (and the
// same rule for any n): the cage's bounding box made a cube of side s (its
// longest side) about its centre, padded by 2.1 s / (n - 2) on every side
// and cut into n + 2 cells per axis. Axes shorter than the longest keep only
// the cells from two before the cage's box to two after it (the others are
// outside and change nothing), so the cell centres are Blender's exactly.
// box_min, box_max: the cage's bounding box (non-empty); n >= 8.
GridLayout blender_layout(const Eigen::Vector3d& box_min, const Eigen::Vector3d& box_max, int n);

// Where the segment from the centre of cell `cell` to its neighbour in
// direction `dir` first meets the cage: at distance len from the centre
// (len in (0, h], clamped below at 1e-6 h), on triangle tri, with barycentric
// coordinates bary there (the boundary values of the harmonic functions).
struct Cut {
  std::int64_t key;  // cell * 6 + dir
  float len;
  int tri;
  std::array<float, 3> bary;
};

// Every cut of the grid (sorted by key, one per cell and direction: the
// closest crossing) for the cage (CV #C by 3, CF #T by 3). A crossing is found
// by casting each line of cell centres through each triangle with a
// watertight point-in-triangle test (edge functions evaluated the same way
// for both triangles of an edge, ties owned by one side), so a line through a
// cage edge or vertex crosses the surface once, not zero or two times.
std::vector<Cut> grid_cuts(const MatrixX3d& CV, const MatrixX3i& CF, const GridLayout& grid,
                           Progress& progress);

// The boundary value at a cut, as up to 4 cage vertices and their weights
// (unused slots: vertex -1, weight 0).
struct BoundaryValue {
  std::array<int, 4> v;
  std::array<float, 4> w;
};

// Per cut: the cage's interpolant at the crossing. On a triangle of CF, its
// barycentric coordinates; on a triangle that is half of a quad of polygons
// (#P by 4 as Control::polygons, CF its fan triangles in order; empty: CF is
// all triangles), the quad's bilinear coordinates of the crossing (the
// parameters of the nearest point of the bilinear patch), so the boundary
// values do not depend on the diagonal a quad was split along, are linear
// along its edges (matching the neighbouring faces) and are the trilinear
// weights on the faces of a box. Throws InvalidInput when polygons and CF
// disagree.
std::vector<BoundaryValue> boundary_values(const std::vector<Cut>& cuts, const MatrixX3d& CV,
                                           const MatrixX3i& CF, const MatrixX4i& polygons);

// Per row of X (#X by 3): 1 when the point is outside the closed cage (an
// even number of crossings of the ray from it towards +x, with the same
// watertight test), 0 inside. Points on the cage fall on either side.
std::vector<char> outside_cage(const MatrixX3d& X, const MatrixX3d& CV, const MatrixX3i& CF,
                               const GridLayout& grid);

}  // namespace cd::harmonic_detail
