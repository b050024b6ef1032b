// The editor's undo history (src/editor/history.hpp) without GL: the byte cap
// drops the oldest edits and never the newest, a new edit clears the redo
// side, undo and redo run last-in first-out. Edit sizes are computed here
// from the fields (header + label + 2 x rows x 3 doubles), not by the class.
#include <gtest/gtest.h>

#include <vector>

#include "editor/history.hpp"

namespace {

using cd::MatrixX3d;
using cd::editor::Edit;
using cd::editor::History;
using cd::editor::Which;

// A cage edit of `rows` points named by version v (before = 0, after = v).
Edit edit(std::uint64_t v, int rows, std::string label = "move") {
  Edit e{Which::Cage, v, MatrixX3d::Zero(rows, 3), MatrixX3d::Constant(rows, 3, double(v)), std::move(label),
         nullptr, nullptr, nullptr, nullptr};
  return e;
}
// What edit(v, rows, label) holds, by its fields.
std::size_t size_of(int rows, std::size_t label = 4) { return sizeof(Edit) + label + 2 * std::size_t(rows) * 3 * sizeof(double); }

std::vector<std::uint64_t> undo_versions(const History& h) {
  std::vector<std::uint64_t> v;
  for (const Edit& e : h.undo_edits()) v.push_back(e.version);
  return v;
}

TEST(History, EditBytesCountsPointsAndLabel) {
  EXPECT_EQ(edit(1, 100).bytes(), size_of(100));
  EXPECT_EQ(edit(1, 7, "a longer label").bytes(), size_of(7, 14));
}

TEST(History, CapDropsTheOldestByBytes) {
  const std::size_t b = size_of(1000);
  History h(3 * b + b / 2);  // room for three of them
  for (std::uint64_t v = 1; v <= 5; ++v) h.push(edit(v, 1000));
  EXPECT_EQ(undo_versions(h), (std::vector<std::uint64_t>{3, 4, 5}));
  EXPECT_LE(h.undo_bytes(), h.cap_bytes());
  // a cap of exactly three edits keeps three (only more than the cap drops)
  History exact(3 * b);
  for (std::uint64_t v = 1; v <= 4; ++v) exact.push(edit(v, 1000));
  EXPECT_EQ(undo_versions(exact), (std::vector<std::uint64_t>{2, 3, 4}));
}

TEST(History, CapCountsBytesNotEdits) {
  const std::size_t small = size_of(10), big = size_of(10000);
  History h(big + 3 * small);
  h.push(edit(1, 10000));
  for (std::uint64_t v = 2; v <= 4; ++v) h.push(edit(v, 10));
  EXPECT_EQ(undo_versions(h), (std::vector<std::uint64_t>{1, 2, 3, 4}));  // exactly the cap
  h.push(edit(5, 10));  // one small edit more: the big oldest one goes, the small ones stay
  EXPECT_EQ(undo_versions(h), (std::vector<std::uint64_t>{2, 3, 4, 5}));
  EXPECT_EQ(h.undo_bytes(), 4 * small);
}

TEST(History, EditLargerThanTheCapIsKeptAlone) {
  History h(size_of(10));
  h.push(edit(1, 10));
  h.push(edit(2, 5000));  // alone over the cap: the older one goes, the newest stays
  EXPECT_EQ(undo_versions(h), (std::vector<std::uint64_t>{2}));
  h.push(edit(3, 6000));
  EXPECT_EQ(undo_versions(h), (std::vector<std::uint64_t>{3}));
  ASSERT_NE(h.undo_back(), nullptr);
  EXPECT_EQ(h.undo_back()->after(0, 0), 3.0);
}

TEST(History, UndoAndRedoAreLastInFirstOut) {
  History h;
  for (std::uint64_t v = 1; v <= 3; ++v) h.push(edit(v, 2));
  auto a = h.take_undo();
  ASSERT_TRUE(a);
  EXPECT_EQ(a->version, 3u);
  h.undone(std::move(*a));
  auto b = h.take_undo();
  ASSERT_TRUE(b);
  EXPECT_EQ(b->version, 2u);
  h.undone(std::move(*b));
  EXPECT_EQ(h.undo_size(), 1u);
  EXPECT_EQ(h.redo_size(), 2u);
  auto c = h.take_redo();  // the last undone comes back first
  ASSERT_TRUE(c);
  EXPECT_EQ(c->version, 2u);
  h.redone(std::move(*c));
  EXPECT_EQ(undo_versions(h), (std::vector<std::uint64_t>{1, 2}));
  auto d = h.take_redo();
  ASSERT_TRUE(d);
  EXPECT_EQ(d->version, 3u);
  h.redone(std::move(*d));
  EXPECT_FALSE(h.take_redo());
  EXPECT_EQ(undo_versions(h), (std::vector<std::uint64_t>{1, 2, 3}));
}

TEST(History, NewEditClearsRedo) {
  History h;
  for (std::uint64_t v = 1; v <= 3; ++v) h.push(edit(v, 2));
  for (int i = 0; i < 2; ++i) h.undone(std::move(*h.take_undo()));
  ASSERT_EQ(h.redo_size(), 2u);
  ASSERT_TRUE(h.can_redo());
  h.push(edit(9, 2));
  EXPECT_EQ(h.redo_size(), 0u);
  EXPECT_FALSE(h.can_redo());
  EXPECT_EQ(undo_versions(h), (std::vector<std::uint64_t>{1, 9}));
}

TEST(History, EraseAndVisitBothSides) {
  History h;
  for (std::uint64_t v = 1; v <= 4; ++v) h.push(edit(v, 2));
  h.undone(std::move(*h.take_undo()));  // 4 on the redo side
  int seen = 0;
  h.for_each([&](Edit& e) { ++seen, e.after *= 2.0; });
  EXPECT_EQ(seen, 4);
  h.erase_if([](const Edit& e) { return e.version % 2 == 0; });
  EXPECT_EQ(undo_versions(h), (std::vector<std::uint64_t>{1, 3}));
  EXPECT_EQ(h.redo_size(), 0u);  // 4 went
  EXPECT_EQ(h.undo_back()->after(0, 0), 6.0);
  h.clear();
  EXPECT_FALSE(h.can_undo());
  EXPECT_EQ(h.undo_back(), nullptr);
}

}  // namespace
