#pragma once
// A dense Eigen matrix that owns its storage from huge_alloc
// (core/huge_pages.hpp): big blocks are whole, aligned 2 MiB pages mapped
// before the first write, so a fresh bind's weight matrix and rest positions
// cost one fault per 2 MiB instead of one per 4 KiB. It is an
// Eigen::Map<Plain> (every Eigen expression reads and writes it as the plain
// matrix) with value semantics: copies are deep, assignment from an Eigen
// expression resizes first, moves hand the storage over.
#include <Eigen/Core>
#include <cstddef>
#include <utility>

#include "core/huge_pages.hpp"
#include "core/types.hpp"

namespace cd {

template <class Plain>
class HugeMatrix : public Eigen::Map<Plain> {
  using Base = Eigen::Map<Plain>;

 public:
  using Scalar = typename Plain::Scalar;
  static constexpr Eigen::Index kFixedRows = Plain::RowsAtCompileTime;
  static constexpr Eigen::Index kFixedCols = Plain::ColsAtCompileTime;

  HugeMatrix() : Base(nullptr, kFixedRows < 0 ? 0 : kFixedRows, kFixedCols < 0 ? 0 : kFixedCols) {}
  // rows by cols, contents undefined.
  HugeMatrix(Eigen::Index rows, Eigen::Index cols) : HugeMatrix() { resize(rows, cols); }
  HugeMatrix(const HugeMatrix& o) : HugeMatrix() { *this = o; }
  HugeMatrix(HugeMatrix&& o) noexcept : HugeMatrix() { swap(o); }
  template <class Derived>
  HugeMatrix(const Eigen::DenseBase<Derived>& x) : HugeMatrix() {  // NOLINT: as Eigen's own
    *this = x;
  }
  ~HugeMatrix() { huge_free(this->data(), bytes()); }

  HugeMatrix& operator=(const HugeMatrix& o) {
    if (this != &o) {
      resize(o.rows(), o.cols());
      Base::operator=(o);
    }
    return *this;
  }
  HugeMatrix& operator=(HugeMatrix&& o) noexcept {
    HugeMatrix gone;
    gone.swap(o);
    swap(gone);
    return *this;
  }
  // Same aliasing rules as Eigen's own matrices; when the size changes, x is
  // evaluated into the new storage before the old is freed.
  template <class Derived>
  HugeMatrix& operator=(const Eigen::DenseBase<Derived>& x) {
    if (x.rows() * x.cols() == this->size()) {
      rebind(this->data(), x.rows(), x.cols());
      Base::operator=(x);
    } else {
      HugeMatrix fresh(x.rows(), x.cols());
      static_cast<Base&>(fresh) = x;
      swap(fresh);
    }
    return *this;
  }

  // rows by cols. The storage is kept when the number of entries is the same
  // (the contents are then kept, reshaped), else replaced (contents undefined).
  // The old storage is freed before the new one is mapped, so the peak is the
  // larger of the two, not their sum.
  void resize(Eigen::Index rows, Eigen::Index cols) {
    if (rows * cols == this->size()) {
      rebind(this->data(), rows, cols);
      return;
    }
    HugeMatrix().swap(*this);
    rebind(rows * cols > 0 ? static_cast<Scalar*>(huge_alloc(sizeof(Scalar) * rows * cols)) : nullptr, rows, cols);
  }
  void setZero(Eigen::Index rows, Eigen::Index cols) {
    resize(rows, cols);
    Base::setZero();
  }
  using Base::setZero;

  void swap(HugeMatrix& o) noexcept {
    Scalar* p = this->data();
    const Eigen::Index r = this->rows(), c = this->cols();
    rebind(o.data(), o.rows(), o.cols());
    o.rebind(p, r, c);
  }
  std::size_t bytes() const { return sizeof(Scalar) * static_cast<std::size_t>(this->size()); }

 private:
  void rebind(Scalar* p, Eigen::Index rows, Eigen::Index cols) noexcept {
    // Eigen's documented way to point a Map elsewhere.
    new (static_cast<Base*>(this)) Base(p, rows, cols);
  }
};

// Weight matrices (#V by #C, row-major float) and positions (#V by 3, double).
using HugeMatrixXfR = HugeMatrix<MatrixXfR>;
using HugeMatrixX3d = HugeMatrix<MatrixX3d>;

}  // namespace cd
