#pragma once
// Storage of a Binding, mapped before it is written (core/huge_pages.hpp).
//
// The float store of a method whose rows come as double (W and, when it has
// normal terms, Psi): Binding::dense (#V by #C) and Binding::psi (#V by #N)
// sized once, their pages mapped up front (core/huge_pages.hpp), then each
// row rounded to float and written in place by the thread that computed it,
// with the row's outside flag. Green, quad Green and biharmonic coordinates.
#include <algorithm>
#include <cstddef>
#include <vector>

#include "core/deformer.hpp"
#include "core/huge_pages.hpp"

namespace cd {

// Sizes b.rest_vertices to #V by 3 with its pages populated in one call:
// Deformer::bind then copies V_rest into it (an assignment of the same size
// keeps the storage) without a page fault per 4 KiB, which for the short
// binds (FFD, Wachspress) is a good part of a cold bind.
inline void prepare_rest_vertices(Binding& b, int nv) {
  b.rest_vertices.resize(nv, 3);
  populate_pages(b.rest_vertices.data(), sizeof(double) * b.rest_vertices.size());
}

class FloatRowStore {
 public:
  // nn = 0: no Psi. b.dense and b.psi are resized, their contents undefined
  // until every row is stored.
  FloatRowStore(Binding& b, int nv, int nc, int nn) : b_(b), nc_(nc), nn_(nn), outside_(nv, 0) {
    prepare_rest_vertices(b, nv);
    b.dense.resize(nv, nc);
    populate_pages(b.dense.data(), sizeof(float) * b.dense.size());
    if (nn > 0) {
      b.psi.resize(nv, nn);
      populate_pages(b.psi.data(), sizeof(float) * b.psi.size());
    }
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
