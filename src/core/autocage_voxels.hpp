#pragma once
// The voxel stages of the automatic cage (autocage.hpp, steps 1 to 4 before
// the decimation): a solid voxelisation of the mesh, its Euclidean offset, the
// repair to a well-composed set (Latecki 2000) and its boundary as an outward,
// closed 2-manifold triangle mesh, Taubin-smoothed. Internal to
// make_auto_cage; the shapes are cd's (#V by 3, #T by 3).
#include <cstdint>
#include <vector>

#include "core/progress.hpp"
#include "core/types.hpp"

namespace cd::autocage_detail {

using Vec3 = Eigen::Vector3d;

// A box of n[0] x n[1] x n[2] cells of side h from origin, i fastest.
struct Grid {
  int n[3] = {0, 0, 0};
  Vec3 origin = Vec3::Zero();
  double h = 1.0;
  std::vector<std::uint8_t> cells;  // 1: filled

  std::int64_t size() const { return std::int64_t(n[0]) * n[1] * n[2]; }
  std::int64_t index(int i, int j, int k) const {
    return i + std::int64_t(n[0]) * (j + std::int64_t(n[1]) * k);
  }
  bool filled(int i, int j, int k) const {
    if (i < 0 || j < 0 || k < 0 || i >= n[0] || j >= n[1] || k >= n[2]) return false;
    return cells[index(i, j, k)] != 0;
  }
};

// Marks every cell whose box overlaps the axis-aligned box of a piece of
// triangle abc (split until its edges are shorter than a cell; depth: the
// splits so far, at most 12): a superset of the cells the triangle touches.
void mark_triangle(Grid& g, const Vec3& a, const Vec3& b, const Vec3& c, int depth);
// Fills every empty cell the outside cannot reach by a 6-connected flood
// fill from the corner cell (interiors and cavities); returns how many cells
// changed. The border layer of the grid must be empty.
std::int64_t fill_interior(Grid& g);
// Fills every cell within r cells (Euclidean, between cell centres) of a
// filled one: an exact distance transform, one axis at a time.
void dilate(Grid& g, double r);
// Fills cells until no 2x2x2 block has a critical configuration, so the
// boundary is a 2-manifold; honours Cancel.
void make_well_composed(Grid& g, Progress& progress);
// The boundary faces between filled and empty cells as triangles (two per
// square), outward, over shared corner vertices.
void extract_boundary(const Grid& g, MatrixX3d& V, MatrixX3i& F);
// Taubin's lambda|mu smoothing (1995) over the mesh's edge neighbours,
// iterations rounds of both.
void taubin_smooth(MatrixX3d& V, const MatrixX3i& F, int iterations);

}  // namespace cd::autocage_detail
