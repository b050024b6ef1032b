#pragma once
// The float store of a method whose rows come as double (W and, when it has
// normal terms, Psi): Binding::dense (#V by #C) and Binding::psi (#V by #N)
// sized once from the weight storage (core/weight_storage.hpp: reused, or
// fresh with its pages mapped up front), then each
// row rounded to float and written in place by the thread that computed it,
// with the row's outside flag. Green, quad Green and biharmonic coordinates.
#include <algorithm>
#include <cstddef>
#include <vector>

#include "core/deformer.hpp"
#include "core/weight_storage.hpp"

namespace cd {

class FloatRowStore {
 public:
  // nn = 0: no Psi. b.dense and b.psi are resized, their contents undefined
  // until every row is stored.
  FloatRowStore(Binding& b, int nv, int nc, int nn) : b_(b), nc_(nc), nn_(nn), outside_(nv, 0) {
    b.dense = take_weight_matrix(nv, nc);
    if (nn > 0) b.psi = take_weight_matrix(nv, nn);
  }
  // Row v: phi (#C values), psi (#N values, unread when nn = 0).
  void store(int v, const double* phi, const double* psi, bool outside) {
    outside_[v] = outside;
    float* pr = b_.dense.data() + static_cast<std::ptrdiff_t>(v) * nc_;
    for (int i = 0; i < nc_; ++i) pr[i] = static_cast<float>(phi[i]);
    float* qr = b_.psi.data() + static_cast<std::ptrdiff_t>(v) * nn_;
    for (int j = 0; j < nn_; ++j) qr[j] = static_cast<float>(psi[j]);
  }
  // Rows flagged outside.
  int outside_count() const {
    return static_cast<int>(std::count(outside_.begin(), outside_.end(), 1));
  }

 private:
  Binding& b_;
  int nc_, nn_;
  std::vector<char> outside_;
};

}  // namespace cd
