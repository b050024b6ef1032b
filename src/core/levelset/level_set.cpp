// cd::LevelSet: the grid and the voxelisation of meshes (OpenVDB
// meshToLevelSet). See the header.
#include "core/levelset/level_set.hpp"

#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/MeshToVolume.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <unordered_map>

#include "core/errors.hpp"
#include "core/geometry.hpp"
#include "core/levelset/level_set_impl.hpp"
#include "core/memory_budget.hpp"

namespace cd {

namespace levelset_detail {

void ensure_openvdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

void check_voxel(double voxel, double half_width) {
  if (!std::isfinite(voxel) || !(voxel > 0.0))
    throw InvalidInput("The level set's voxel size must be a positive finite number (--voxel).");
  if (!std::isfinite(half_width) || half_width < 2.0)
    throw InvalidInput("The level set's narrow band must be at least 2 voxels wide on each side.");
}

openvdb::math::Transform::Ptr local_transform(double voxel) {
  return openvdb::math::Transform::createLinearTransform(voxel);
}

}  // namespace levelset_detail

using namespace levelset_detail;

LevelSet::LevelSet() : impl_(std::make_unique<Impl>()) {}
LevelSet::~LevelSet() = default;
LevelSet::LevelSet(LevelSet&&) noexcept = default;
LevelSet& LevelSet::operator=(LevelSet&&) noexcept = default;
LevelSet::LevelSet(const LevelSet& other) : impl_(std::make_unique<Impl>(*other.impl_)) {
  if (other.impl_->grid) impl_->grid = other.impl_->grid->deepCopy();
}
LevelSet& LevelSet::operator=(const LevelSet& other) {
  if (this != &other) *this = LevelSet(other);
  return *this;
}

bool LevelSet::empty() const { return !impl_->grid || impl_->grid->activeVoxelCount() == 0; }

double LevelSet::voxel_size() const {
  return impl_->grid ? impl_->grid->transform().voxelSize()[0] : 0.0;
}

std::int64_t LevelSet::active_voxels() const {
  return impl_->grid ? static_cast<std::int64_t>(impl_->grid->activeVoxelCount()) : 0;
}

double LevelSet::memory_bytes() const {
  return impl_->grid ? static_cast<double>(impl_->grid->memUsage()) : 0.0;
}

double LevelSet::value(const Eigen::Vector3d& p) const {
  if (!impl_->grid) return 0.0;
  const Eigen::Vector3d q = p - impl_->origin;
  openvdb::tools::GridSampler<openvdb::FloatGrid, openvdb::tools::BoxSampler> sampler(*impl_->grid);
  return sampler.wsSample(openvdb::Vec3d(q.x(), q.y(), q.z()));
}

void LevelSet::bounds(Eigen::Vector3d& lo, Eigen::Vector3d& hi) const {
  lo.setZero();
  hi.setZero();
  if (empty()) return;
  const openvdb::CoordBBox box = impl_->grid->evalActiveVoxelBoundingBox();
  const double h = voxel_size();
  for (int k = 0; k < 3; ++k) {
    lo[k] = impl_->origin[k] + h * box.min()[k];
    hi[k] = impl_->origin[k] + h * box.max()[k];
  }
}

double level_set_bytes_estimate(double area, double voxel, double half_width) {
  // Active band: area/h² columns of 2·half_width voxels. Leaves (8³) along a
  // curved band are about a third full; meshToLevelSet keeps an Int32
  // closest-primitive grid beside the float grid, and advection adds two
  // TVD-RK buffers and a velocity per voxel: ~48 bytes per active voxel.
  const double voxels = area / (voxel * voxel) * (2.0 * half_width + 1.0);
  return 48.0 * voxels + 1e6;
}

int count_boundary_edges(const MatrixX3i& F) {
  std::unordered_map<std::uint64_t, int> count;
  count.reserve(static_cast<std::size_t>(F.rows()) * 2);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      std::uint64_t a = static_cast<std::uint32_t>(F(f, k));
      std::uint64_t b = static_cast<std::uint32_t>(F(f, (k + 1) % 3));
      if (a > b) std::swap(a, b);
      ++count[(a << 32) | b];
    }
  int open = 0;
  for (const auto& [key, n] : count) open += n == 1 ? 1 : 0;
  return open;
}

LevelSet LevelSet::from_mesh(const MatrixX3d& V, const MatrixX3i& F, double voxel,
                             std::vector<std::string>* warnings, const LevelSetOptions& options) {
  check_voxel(voxel, options.half_width);
  if (V.rows() == 0 || F.rows() == 0)
    throw InvalidInput("The mesh to voxelise has no triangles.");
  if (!V.allFinite()) throw InvalidInput("The mesh to voxelise has a NaN or infinite coordinate.");
  if (F.minCoeff() < 0 || F.maxCoeff() >= V.rows())
    throw InvalidInput("The mesh to voxelise has a triangle with a vertex index out of range.");

  const int open = count_boundary_edges(F);
  if (open > 0) {
    const std::string what = "The mesh has " + std::to_string(open) +
                             " boundary edges (it is not closed), so inside and outside are not defined near the holes";
    if (!warnings)
      throw InvalidInput(what + "; close the holes (e.g. in MeshLab: Fill Holes) before voxelising.");
    warnings->push_back(what + "; the level set's sign there comes from a flood fill and may be wrong.");
  }

  double area = 0.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  const double bytes = level_set_bytes_estimate(area, voxel, options.half_width);
  char advice[160];
  std::snprintf(advice, sizeof advice, "use a larger --voxel (now %g; the bounding-box diagonal is %g)",
                voxel, bounding_box(V).diagonal());
  require_memory(bytes, "A level set of this mesh at this voxel size", advice);

  ensure_openvdb();
  LevelSet out;
  out.impl_->origin = bounding_box(V).min;
  out.impl_->half_width = options.half_width;
  std::vector<openvdb::Vec3s> points(static_cast<std::size_t>(V.rows()));
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    const Eigen::Vector3d q = V.row(i).transpose() - out.impl_->origin;
    points[static_cast<std::size_t>(i)] = openvdb::Vec3s(float(q.x()), float(q.y()), float(q.z()));
  }
  std::vector<openvdb::Vec3I> tris(static_cast<std::size_t>(F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    tris[static_cast<std::size_t>(f)] = openvdb::Vec3I(F(f, 0), F(f, 1), F(f, 2));
  out.impl_->grid = openvdb::tools::meshToLevelSet<openvdb::FloatGrid>(
      *local_transform(voxel), points, tris, float(options.half_width));
  return out;
}

}  // namespace cd
