#pragma once
// The OpenVDB side of cd::LevelSet, shared by its translation units only.
// The grid lives in a local frame: its transform is a pure scale by the voxel
// size h, and world = origin + local, with origin kept in double, so float
// precision does not depend on where the surface sits.
#include <openvdb/openvdb.h>

#include <Eigen/Core>

#include "core/levelset/level_set.hpp"

namespace cd {

struct LevelSet::Impl {
  openvdb::FloatGrid::Ptr grid;  // narrow-band SDF, negative inside
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  double half_width = 3.0;
};

namespace levelset_detail {

// openvdb::initialize() once per process (thread-safe).
void ensure_openvdb();

// Throws InvalidInput unless voxel is finite and positive, and half_width ≥ 2.
void check_voxel(double voxel, double half_width);

// The local-frame transform of a grid of voxel size h.
openvdb::math::Transform::Ptr local_transform(double voxel);

}  // namespace levelset_detail
}  // namespace cd
