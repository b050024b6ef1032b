// Analytic implicit surfaces as level sets: sphere (OpenVDB's exact
// createLevelSetSphere), torus and metaballs (the implicit function sampled
// on a dense box of voxels, then rebuilt as a narrow-band signed distance by
// openvdb::tools::levelSetRebuild).
#include <openvdb/tools/Dense.h>
#include <openvdb/tools/LevelSetRebuild.h>
#include <openvdb/tools/LevelSetSphere.h>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>

#include "core/errors.hpp"
#include "core/levelset/level_set.hpp"
#include "core/levelset/level_set_impl.hpp"
#include "core/memory_budget.hpp"

namespace cd {

using namespace levelset_detail;

namespace {

// Samples phi (negative inside; its zero set the surface, any scale) at the
// voxel centres of the box [lo, hi] (world), and rebuilds the narrow band of
// its zero level set. The grid's origin is lo.
void sample_and_rebuild(LevelSet::Impl& impl, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                        double voxel, double half_width,
                        const std::function<double(const Eigen::Vector3d&)>& phi) {
  const Eigen::Vector3d extent = (hi - lo) / voxel;
  const double cells = (extent.array() + 1.0).prod();
  require_memory(8.0 * cells + 1e6, "Sampling this implicit surface at this voxel size",
                 "use a larger --voxel");
  ensure_openvdb();
  impl.origin = lo;
  impl.half_width = half_width;
  const openvdb::CoordBBox box(openvdb::Coord(0, 0, 0),
                               openvdb::Coord(int(std::ceil(extent.x())), int(std::ceil(extent.y())),
                                              int(std::ceil(extent.z()))));
  openvdb::tools::Dense<float, openvdb::tools::LayoutXYZ> dense(box);
  const int nx = box.dim().x(), ny = box.dim().y(), nz = box.dim().z();
#pragma omp parallel for schedule(static)
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k)
        dense.setValue(openvdb::Coord(i, j, k),
                       float(phi(lo + voxel * Eigen::Vector3d(i, j, k))));
  openvdb::FloatGrid sampled(float(half_width * voxel));
  sampled.setTransform(local_transform(voxel));
  openvdb::tools::copyFromDense(dense, sampled.tree(), 0.0f);
  impl.grid = openvdb::tools::levelSetRebuild(sampled, 0.0f, float(half_width));
}

}  // namespace

LevelSet LevelSet::sphere(const Eigen::Vector3d& center, double radius, double voxel,
                          const LevelSetOptions& options) {
  check_voxel(voxel, options.half_width);
  if (!center.allFinite() || !std::isfinite(radius) || !(radius > 0.0))
    throw InvalidInput("The sphere needs a finite centre and a positive radius (--sphere cx,cy,cz,r).");
  if (!(radius > 2.0 * voxel))
    throw InvalidInput("The sphere's radius must be more than two voxels; use a smaller --voxel.");
  const double area = 4.0 * M_PI * radius * radius;
  require_memory(level_set_bytes_estimate(area, voxel, options.half_width),
                 "A level set of this sphere at this voxel size", "use a larger --voxel");
  ensure_openvdb();
  LevelSet out;
  out.impl_->origin = center;  // the grid is centred on the sphere: local centre 0
  out.impl_->half_width = options.half_width;
  out.impl_->grid = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(
      float(radius), openvdb::Vec3f(0.0f), float(voxel), float(options.half_width));
  return out;
}

LevelSet LevelSet::torus(const Eigen::Vector3d& center, const Eigen::Vector3d& axis, double R,
                         double r, double voxel, const LevelSetOptions& options) {
  check_voxel(voxel, options.half_width);
  if (!center.allFinite() || !axis.allFinite() || !(axis.norm() > 1e-12) || !std::isfinite(R) ||
      !std::isfinite(r) || !(r > 0.0) || !(R > r))
    throw InvalidInput("The torus needs a finite centre, a non-zero axis and radii R > r > 0.");
  if (!(r > 2.0 * voxel))
    throw InvalidInput("The torus's tube radius must be more than two voxels; use a smaller voxel size.");
  const Eigen::Vector3d a = axis.normalized();
  const double pad = R + r + (options.half_width + 2.0) * voxel;
  LevelSet out;
  sample_and_rebuild(*out.impl_, center.array() - pad, center.array() + pad, voxel,
                     options.half_width, [&](const Eigen::Vector3d& p) {
                       const Eigen::Vector3d q = p - center;
                       const double s = a.dot(q);
                       const double rho = (q - s * a).norm();
                       return std::hypot(rho - R, s) - r;
                     });
  return out;
}

LevelSet LevelSet::metaballs(const std::vector<Metaball>& balls, double threshold, double voxel,
                             const LevelSetOptions& options) {
  check_voxel(voxel, options.half_width);
  if (balls.empty()) throw InvalidInput("A sum of metaballs needs at least one ball.");
  if (!std::isfinite(threshold) || !(threshold > 0.0) || !(threshold < 1.0))
    throw InvalidInput("The metaballs' threshold must be between 0 and 1.");
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (const Metaball& b : balls) {
    if (!b.center.allFinite() || !std::isfinite(b.radius) || !(b.radius > 2.0 * voxel))
      throw InvalidInput("Every metaball needs a finite centre and a radius of more than two voxels.");
    lo = lo.cwiseMin(b.center - Eigen::Vector3d::Constant(b.radius));
    hi = hi.cwiseMax(b.center + Eigen::Vector3d::Constant(b.radius));
  }
  const double pad = (options.half_width + 2.0) * voxel;
  LevelSet out;
  sample_and_rebuild(*out.impl_, lo.array() - pad, hi.array() + pad, voxel, options.half_width,
                     [&](const Eigen::Vector3d& p) {
                       double f = 0.0;
                       for (const Metaball& b : balls) {
                         const double t = (p - b.center).squaredNorm() / (b.radius * b.radius);
                         if (t < 1.0) f += (1.0 - t) * (1.0 - t) * (1.0 - t);
                       }
                       return threshold - f;
                     });
  return out;
}

}  // namespace cd
