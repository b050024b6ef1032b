#pragma once
// Automatic enclosing cage for a triangle mesh (`cagedeform cage` and the
// editor's "Make cage" button).
//
// The pipeline follows the spirit of libigl's lazy cage (offset surface,
// decimation, bisection on the offset) and of Nested Cages (Sacht et al.
// 2015, "Nested Cages", SIGGRAPH Asia) for the final "push out until it
// encloses" step, with a voxel offset instead of a signed-distance one:
//   1. conservative solid voxelisation: every cell touched by a triangle, plus
//      every cell not reachable from the outside by a flood fill;
//   2. dilation by the offset with an exact Euclidean distance transform;
//   3. repair to a well-composed voxel set (Latecki 2000), whose boundary is a
//      closed 2-manifold; boundary quads as triangles, outward;
//   4. Taubin smoothing, then quadric decimation (OpenMesh DecimaterT +
//      ModQuadricT + ModNormalFlippingT) to the target vertex count;
//   5. push-out: cage vertices of faces crossing the mesh move outward along
//      their normals (a quarter voxel per round) until no mesh triangle
//      crosses the cage; then the cage is verified: no self-intersection,
//      every mesh vertex at winding number >= 1/2, positive volume. A failed
//      attempt is retried with the offset grown 1.5x; after a failure and a
//      success, one bisection step tries the midpoint offset and keeps the
//      tighter cage if it passes.
// Typical figures (N = 200, 96 voxels, 2 cores): 200 vertices, 1.5x to 1.65x
// the mesh volume (convex hulls: 2.4x to 3.8x), 1 to 5 s on the libcgal-demo
// armadillo, camel, elephant and cow (bench/bench_autocage.cpp).
//
// Usage (CLI or an editor worker thread):
//   cd::Progress progress;                 // the UI polls progress.fraction()
//   cd::AutoCageOptions opt;               // and may call progress.cancel()
//   opt.target_vertices = 200;
//   cd::AutoCage cage = cd::make_auto_cage(mesh, opt, progress);
//   cd::Control control = cd::make_cage(cd::make_mesh(cage.V, cage.F));
#include <string>

#include "core/mesh.hpp"
#include "core/progress.hpp"

namespace cd {

struct AutoCageOptions {
  int target_vertices = 200;  // the cage gets at most this many vertices (>= 8)
  // Initial offset of the cage from the mesh, in model units; <= 0: automatic
  // (1.5 voxels). The generator may grow it when a tighter cage fails.
  double offset = 0.0;
  int resolution = 0;  // voxels along the longest box side; 0: automatic (by target)
  int max_attempts = 6;
};

struct AutoCage {
  MatrixX3d V;  // #C by 3 cage vertices
  MatrixX3i F;  // #T by 3 triangles, outward (counter-clockwise seen from outside)
  double offset = 0.0;       // the voxel offset that produced it (model units)
  int resolution = 0;        // voxels along the longest side
  int attempts = 0;          // pipeline runs (offsets tried)
  double mesh_volume = 0.0;  // |signed volume| of the input mesh
  double cage_volume = 0.0;  // signed volume of the cage (> 0)
  double seconds = 0.0;
};

// Builds a closed, 2-manifold, outward, self-intersection-free cage with
// options.target_vertices vertices (more only when no legal collapse is left,
// e.g. a tiny target on a high-genus voxel surface: check V.rows()) in total
// (separate parts of the mesh far apart get separate closed components),
// enclosing every vertex and triangle of mesh (mesh.F non-empty; a closed mesh gives the tightest cage, an open one
// is treated as the surface it is). Reports progress in [0, 1] and stages;
// throws Cancelled through progress.check(), InvalidInput for an empty mesh or
// a target below 8, SolverError when no attempt produced a valid cage.
AutoCage make_auto_cage(const Mesh& mesh, const AutoCageOptions& options, Progress& progress);

// True when two faces of the closed triangle cage (V #C by 3, F #T by 3)
// that share no edge intersect (faces sharing a vertex: their opposite
// edges are tested). The check of a generated cage, also used live while a
// rest cage is edited.
bool cage_self_intersects(const MatrixX3d& V, const MatrixX3i& F);

}  // namespace cd
