// The triangles' draw order (editor/draw_order.hpp): the same triangles, each
// with its vertices in their order, in an order a small vertex cache reuses.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <random>
#include <set>
#include <tuple>

#include "editor/draw_order.hpp"

namespace {

using cd::MatrixX3d;
using cd::MatrixX3i;

// A UV sphere of radius r about c: rings x segs quads, each two triangles.
void sphere(int rings, int segs, double r, const Eigen::RowVector3d& c, MatrixX3d& V, MatrixX3i& F) {
  V.resize((rings + 1) * segs, 3);
  for (int i = 0; i <= rings; ++i)
    for (int j = 0; j < segs; ++j) {
      const double th = M_PI * (0.02 + 0.96 * i / rings), ph = 2 * M_PI * j / segs;
      V.row(i * segs + j) = c + r * Eigen::RowVector3d(std::sin(th) * std::cos(ph), std::cos(th),
                                                       std::sin(th) * std::sin(ph));
    }
  F.resize(2 * rings * segs, 3);
  int t = 0;
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segs; ++j) {
      const int a = i * segs + j, b = i * segs + (j + 1) % segs, d = a + segs, e = b + segs;
      F.row(t++) << a, d, e;
      F.row(t++) << a, e, b;
    }
}

// Vertices shaded per triangle by a FIFO cache of 32 vertices (the average
// cache miss ratio: 3 with no reuse, about 0.5 at best).
double misses_per_triangle(const MatrixX3i& F) {
  std::deque<int> fifo;
  std::set<int> in;
  long misses = 0;
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int v = F(t, k);
      if (in.count(v)) continue;
      ++misses;
      fifo.push_back(v);
      in.insert(v);
      if (fifo.size() > 32) {
        in.erase(fifo.front());
        fifo.pop_front();
      }
    }
  return double(misses) / double(F.rows());
}

// Each triangle as its rotation that starts at its smallest index: equal for
// the same triangle with the same orientation.
std::multiset<std::tuple<int, int, int>> oriented(const MatrixX3i& F) {
  std::multiset<std::tuple<int, int, int>> s;
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    int a = F(t, 0), b = F(t, 1), c = F(t, 2);
    while (a > b || a > c) std::tie(a, b, c) = std::make_tuple(b, c, a);
    s.emplace(a, b, c);
  }
  return s;
}

MatrixX3i shuffled(const MatrixX3i& F, unsigned seed) {
  std::vector<int> order(F.rows());
  for (int i = 0; i < int(order.size()); ++i) order[i] = i;
  std::mt19937 rng(seed);
  std::shuffle(order.begin(), order.end(), rng);
  MatrixX3i out(F.rows(), 3);
  for (int i = 0; i < int(order.size()); ++i) out.row(i) = F.row(order[i]);
  return out;
}

}  // namespace

TEST(DrawOrder, ShuffledTrianglesComeBackInAnOrderTheCacheReuses) {
  MatrixX3d V;
  MatrixX3i F;
  sphere(120, 200, 1.0, Eigen::RowVector3d::Zero(), V, F);
  const MatrixX3i scrambled = shuffled(F, 7);
  ASSERT_GT(misses_per_triangle(scrambled), 2.5);
  const MatrixX3i drawn = cd::editor::triangles_in_draw_order(scrambled, V);
  EXPECT_EQ(oriented(drawn), oriented(scrambled)) << "the same triangles, each facing the same way";
  EXPECT_LT(misses_per_triangle(drawn), 1.0);
}

TEST(DrawOrder, FarFromTheOriginAndFlatOrTinyMeshesKeepEveryTriangle) {
  MatrixX3d V;
  MatrixX3i F;
  // millimetres, 1e4 from the origin: the box, not the coordinates, sets the code
  sphere(60, 80, 5.0, Eigen::RowVector3d(1e4, -2e4, 3e4), V, F);
  const MatrixX3i scrambled = shuffled(F, 11);
  const MatrixX3i drawn = cd::editor::triangles_in_draw_order(scrambled, V);
  EXPECT_EQ(oriented(drawn), oriented(scrambled));
  EXPECT_LT(misses_per_triangle(drawn), 1.0);
  // a flat mesh (zero extent on y) and a single triangle
  MatrixX3d flat = V;
  flat.col(1).setConstant(3.0);
  EXPECT_EQ(oriented(cd::editor::triangles_in_draw_order(scrambled, flat)), oriented(scrambled));
  const MatrixX3i one = scrambled.topRows(1);
  EXPECT_EQ(cd::editor::triangles_in_draw_order(one, V), one);
}
