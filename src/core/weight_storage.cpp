#include "core/weight_storage.hpp"

#include <atomic>
#include <deque>
#include <mutex>


namespace cd {

namespace {

constexpr std::size_t kMaxKept = 2;
std::atomic<std::uint64_t> reused{0};
constexpr std::size_t kMaxKeptBytes = std::size_t(2) << 30;

std::mutex& pool_mutex() {
  static std::mutex m;
  return m;
}

// Newest last.
std::deque<HugeMatrixXfR>& pool() {
  static std::deque<HugeMatrixXfR> p;
  return p;
}

std::size_t bytes_of(const HugeMatrixXfR& m) { return sizeof(float) * static_cast<std::size_t>(m.size()); }

void keep(HugeMatrixXfR&& m) {
  if (m.size() == 0 || bytes_of(m) > kMaxKeptBytes) return;
  std::deque<HugeMatrixXfR> dropped;  // freed outside the lock
  {
    std::lock_guard<std::mutex> lock(pool_mutex());
    auto& p = pool();
    p.emplace_back();
    p.back().swap(m);
    std::size_t total = 0;
    for (const auto& k : p) total += bytes_of(k);
    while (p.size() > kMaxKept || total > kMaxKeptBytes) {
      total -= bytes_of(p.front());
      dropped.emplace_back();
      dropped.back().swap(p.front());
      p.pop_front();
    }
  }
}

}  // namespace

HugeMatrixXfR take_weight_matrix(Eigen::Index rows, Eigen::Index cols) {
  HugeMatrixXfR m;
  std::deque<HugeMatrixXfR> stale;  // freed outside the lock
  {
    std::lock_guard<std::mutex> lock(pool_mutex());
    auto& p = pool();
    for (auto it = p.rbegin(); it != p.rend(); ++it)
      if (it->size() == rows * cols) {
        m.swap(*it);
        p.erase(std::next(it).base());
        break;
      }
    if (m.size() == 0) stale.swap(p);
  }
  if (m.size() == rows * cols && rows * cols > 0) {
    m.resize(rows, cols);  // same number of entries: Eigen keeps the buffer
    reused.fetch_add(1, std::memory_order_relaxed);
    return m;
  }
  m.resize(rows, cols);
  return m;
}

void give_back_weights(Binding&& b) {
  keep(std::move(b.dense));
  keep(std::move(b.psi));
  b.dense.resize(0, 0);
  b.psi.resize(0, 0);
}

void release_weight_storage() {
  std::deque<HugeMatrixXfR> dropped;
  {
    std::lock_guard<std::mutex> lock(pool_mutex());
    dropped.swap(pool());
  }
}

std::uint64_t weight_matrices_reused() { return reused.load(std::memory_order_relaxed); }

std::size_t kept_weight_bytes() {
  std::lock_guard<std::mutex> lock(pool_mutex());
  std::size_t total = 0;
  for (const auto& k : pool()) total += bytes_of(k);
  return total;
}

}  // namespace cd
