#include "editor/draw_order.hpp"

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

namespace cd::editor {

namespace {

// The 10 low bits of x spread to every third bit of a 30-bit word.
std::uint32_t spread3(std::uint32_t x) {
  x &= 0x3ffu;
  x = (x | (x << 16)) & 0x030000ffu;
  x = (x | (x << 8)) & 0x0300f00fu;
  x = (x | (x << 4)) & 0x030c30c3u;
  x = (x | (x << 2)) & 0x09249249u;
  return x;
}

}  // namespace

MatrixX3i triangles_in_draw_order(const MatrixX3i& F, const MatrixX3d& V) {
  const Eigen::Index nf = F.rows();
  if (nf < 2 || V.rows() == 0) return F;
  const Eigen::RowVector3d lo = V.colwise().minCoeff(), hi = V.colwise().maxCoeff();
  const Eigen::RowVector3d extent = (hi - lo).cwiseMax(1e-300);
  std::vector<std::uint32_t> code(static_cast<std::size_t>(nf));
  for (Eigen::Index f = 0; f < nf; ++f) {
    const Eigen::RowVector3d c = (V.row(F(f, 0)) + V.row(F(f, 1)) + V.row(F(f, 2))) / 3.0;
    std::uint32_t q[3];
    for (int a = 0; a < 3; ++a)
      q[a] = static_cast<std::uint32_t>(std::clamp((c[a] - lo[a]) / extent[a], 0.0, 1.0) * 1023.0);
    code[static_cast<std::size_t>(f)] = spread3(q[0]) | (spread3(q[1]) << 1) | (spread3(q[2]) << 2);
  }
  std::vector<Eigen::Index> order(static_cast<std::size_t>(nf));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
    return code[static_cast<std::size_t>(a)] < code[static_cast<std::size_t>(b)];
  });
  MatrixX3i out(nf, 3);
  for (Eigen::Index k = 0; k < nf; ++k) out.row(k) = F.row(order[static_cast<std::size_t>(k)]);
  return out;
}

}  // namespace cd::editor
