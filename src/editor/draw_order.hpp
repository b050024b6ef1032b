#pragma once
// The mesh's triangles in an order that draws fast on a vertex cache. No GL.
#include "core/types.hpp"

namespace cd::editor {

// F's triangles (#F by 3, indices into V's #V rows) sorted by the Morton code
// (Z-order, 10 bits an axis) of their centroids in V's bounding box, so that
// consecutive triangles share vertices: a post-transform vertex cache (the
// GPU's, or llvmpipe's draw module deduplicating the vertices of an index
// range) then shades each vertex about once instead of up to six times. Each
// triangle keeps its vertices in their order (so its orientation); the sort is
// stable. V's entries must be finite (the mesh readers refuse others): a NaN
// centroid has no place on the curve. Nothing may rely on the GPU's triangle index (gl_PrimitiveID).
MatrixX3i triangles_in_draw_order(const MatrixX3i& F, const MatrixX3d& V);

}  // namespace cd::editor
