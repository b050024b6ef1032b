#pragma once
// Small controls for the editor's model tests (no GL): a box cage and a
// moved copy of points.
#include <memory>

#include "core/cage.hpp"

namespace cd::editor_test {

// The box [-1, 1]^3 as a cage of n cells a side.
inline std::shared_ptr<const Control> box(int n) {
  return std::make_shared<Control>(make_box_cage(Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(1, 1, 1), n));
}

// P with dx added to every x.
inline MatrixX3d moved(const MatrixX3d& P, double dx) {
  MatrixX3d Q = P;
  Q.col(0).array() += dx;
  return Q;
}

}  // namespace cd::editor_test
