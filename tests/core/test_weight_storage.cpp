// The weight storage a rebind reuses: what is given back comes back for a
// matrix of the same number of entries, and a bind into such storage (left
// full of NaN by the test) writes every entry, equal to a fresh bind. And
// the huge-page matrix that storage is: 2 MiB-aligned when big, zero-filled
// when fresh, with the value semantics of Eigen's own matrices.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#ifdef __linux__
#include <sys/mman.h>
#include <unistd.h>
#endif

#include "core/deformer.hpp"
#include "core/huge_pages.hpp"
#include "core/weight_storage.hpp"
#include "test_util.hpp"

namespace {

using cd::Binding;
using cd::MatrixXfR;

TEST(WeightStorage, GivenBackStorageReturnsForTheSameEntryCountOnly) {
  cd::release_weight_storage();
  Binding b;
  b.dense = cd::take_weight_matrix(300, 40);
  ASSERT_EQ(b.dense.rows(), 300);
  ASSERT_EQ(b.dense.cols(), 40);
  const float* kept = b.dense.data();
  cd::give_back_weights(std::move(b));
  EXPECT_EQ(b.dense.size(), 0);
  EXPECT_EQ(cd::kept_weight_bytes(), sizeof(float) * 300 * 40);
  cd::HugeMatrixXfR same = cd::take_weight_matrix(40, 300);  // the same count, reshaped
  EXPECT_EQ(same.data(), kept);
  EXPECT_EQ(same.rows(), 40);
  EXPECT_EQ(cd::kept_weight_bytes(), 0u);
  Binding back;
  back.dense = std::move(same);
  cd::give_back_weights(std::move(back));
  const MatrixXfR other = cd::take_weight_matrix(301, 40);  // another count: fresh,
  EXPECT_NE(other.data(), kept);
  EXPECT_EQ(cd::kept_weight_bytes(), 0u);  // and what was kept is freed
}

TEST(WeightStorage, KeepsTheTwoNewestMatrices) {
  cd::release_weight_storage();
  const float* data[3];
  for (int k = 0; k < 3; ++k) {
    Binding b;
    b.dense = MatrixXfR(100 + k, 10);
    data[k] = b.dense.data();
    cd::give_back_weights(std::move(b));
  }
  EXPECT_EQ(cd::kept_weight_bytes(), sizeof(float) * 10 * (101 + 102));
  EXPECT_EQ(cd::take_weight_matrix(102, 10).data(), data[2]);
  EXPECT_EQ(cd::take_weight_matrix(101, 10).data(), data[1]);
  EXPECT_EQ(cd::kept_weight_bytes(), 0u);
  cd::release_weight_storage();
}

TEST(HugeMatrix, ABigFreshMatrixIsWholeAlignedHugePagesReadingZero) {
  cd::HugeMatrixXfR m(1000, 300);  // 1.2 MB: over the huge-page threshold
  ASSERT_GE(m.bytes(), cd::kHugeAllocMin);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(m.data()) % (std::uintptr_t(2) << 20), 0u);
  int nonzero = 0;
  for (Eigen::Index i = 0; i < m.size(); ++i) nonzero += m.data()[i] != 0.f;
  EXPECT_EQ(nonzero, 0);
  m.setConstant(3.f);  // every byte writable
  EXPECT_EQ(m(999, 299), 3.f);
  const cd::HugeMatrixXfR small(10, 10);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(small.data()) % 64, 0u);
}

#ifdef __linux__
// populate_pages on an unaligned range of a fresh mapping that already holds
// a few written bytes: afterwards the kernel (mincore) reports every page of
// the range resident, the written bytes are unchanged and the rest reads zero.
TEST(HugePages, PopulateMapsEveryPageOfTheRangeAndKeepsItsContents) {
  const std::size_t page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  const std::size_t len = std::size_t(12) << 20;
  void* map = mmap(nullptr, len, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  ASSERT_NE(map, MAP_FAILED);
  auto* bytes = static_cast<unsigned char*>(map);
  // a range whose ends are not on 2 MiB (nor 4 KiB) boundaries
  const std::size_t off = 3 * page + 100, n = (std::size_t(9) << 20) + 5 * page + 17;
  unsigned char* data = bytes + off;
  const std::vector<std::size_t> marks = {0, 12345, std::size_t(3) << 20, n / 2 + 7, n - 1};
  for (std::size_t k = 0; k < marks.size(); ++k) data[marks[k]] = static_cast<unsigned char>(17 + k);
  cd::populate_pages(data, n);
  const std::size_t first = off / page, last = (off + n + page - 1) / page;
  std::vector<unsigned char> resident(len / page);
  ASSERT_EQ(mincore(map, len, resident.data()), 0);
  std::size_t missing = 0;
  for (std::size_t p = first; p < last; ++p) missing += (resident[p] & 1) == 0;
  EXPECT_EQ(missing, 0u) << "of " << last - first << " pages";
  for (std::size_t k = 0; k < marks.size(); ++k) EXPECT_EQ(data[marks[k]], 17 + k) << "byte " << marks[k];
  std::size_t nonzero = 0;
  for (std::size_t i = 0; i < n; ++i) nonzero += data[i] != 0;
  EXPECT_EQ(nonzero, marks.size());
  munmap(map, len);
}
#endif

TEST(HugeMatrix, CopiesAreDeepMovesHandOverReshapesKeepTheStorage) {
  MatrixXfR a(400, 250);  // 400 KB: huge
  for (Eigen::Index i = 0; i < a.size(); ++i) a.data()[i] = static_cast<float>(i % 9973);
  cd::HugeMatrixXfR m = a;
  ASSERT_EQ(m.rows(), 400);
  ASSERT_EQ(m.cols(), 250);
  EXPECT_TRUE(m == a);
  cd::HugeMatrixXfR copy = m;
  EXPECT_NE(copy.data(), m.data());
  copy(7, 7) = -1.f;
  EXPECT_EQ(m(7, 7), a(7, 7));
  const float* storage = m.data();
  cd::HugeMatrixXfR moved = std::move(m);
  EXPECT_EQ(moved.data(), storage);
  EXPECT_EQ(m.size(), 0);
  moved.resize(250, 400);  // the same count: the same storage, row-major order kept
  EXPECT_EQ(moved.data(), storage);
  EXPECT_EQ(moved(1, 0), a.data()[400]);  // flat index 400
  moved.resize(400, 250);
  moved = moved.topRows(10) * 2.f;  // shrinking, reading itself
  ASSERT_EQ(moved.rows(), 10);
  EXPECT_TRUE(moved == (a.topRows(10) * 2.f));
  moved.resize(0, 7);  // to nothing and back: fresh, writable storage of the new count
  EXPECT_EQ(moved.size(), 0);
  EXPECT_EQ(moved.data(), nullptr);
  moved.resize(700, 300);
  ASSERT_EQ(moved.size(), 700 * 300);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(moved.data()) % (std::uintptr_t(2) << 20), 0u);
  moved.setConstant(5.f);
  EXPECT_EQ(moved(699, 299), 5.f);
  cd::HugeMatrixX3d v;
  EXPECT_EQ(v.rows(), 0);
  EXPECT_EQ(v.cols(), 3);
  v.setZero(5, 3);
  EXPECT_EQ(v.sum(), 0.0);
}

TEST(WeightStorage, ABindIntoReusedStorageWritesEveryEntryAsAFreshBind) {
  const cd::Mesh& mesh = cd::test::test_mesh("cow");
  const cd::Control cage = cd::test::enclosing_cage(mesh.V);
  const cd::Deformer* mvc = cd::find_deformer("mvc");
  cd::BindOptions o;
  cd::Progress p;
  cd::release_weight_storage();
  const Binding fresh = mvc->bind(mesh, cage, o, p);
  ASSERT_GT(fresh.dense.size(), 0);
  Binding poisoned;
  poisoned.dense = MatrixXfR::Constant(fresh.dense.rows(), fresh.dense.cols(),
                                       std::numeric_limits<float>::quiet_NaN());
  const float* reused = poisoned.dense.data();
  cd::give_back_weights(std::move(poisoned));
  const Binding again = mvc->bind(mesh, cage, o, p);
  EXPECT_EQ(again.dense.data(), reused) << "the rebind should have taken the storage given back";
  ASSERT_EQ(again.dense.rows(), fresh.dense.rows());
  ASSERT_EQ(again.dense.cols(), fresh.dense.cols());
  long nan = 0, differ = 0;
  for (Eigen::Index i = 0; i < fresh.dense.size(); ++i) {
    nan += std::isnan(again.dense.data()[i]);
    differ += again.dense.data()[i] != fresh.dense.data()[i];
  }
  EXPECT_EQ(nan, 0);
  EXPECT_EQ(differ, 0);
}

}  // namespace
