// Advection of a cd::LevelSet by the vector-field tools: OpenVDB's
// LevelSetAdvection with the tool's analytic velocity (cd::vf_velocity) as
// its field. See the header for the schemes.
#include <openvdb/tools/LevelSetAdvect.h>
#include <openvdb/tools/Prune.h>
#include <openvdb/tools/SignedFloodFill.h>

#include <algorithm>
#include <atomic>
#include <cmath>

#include "core/errors.hpp"
#include "core/levelset/level_set.hpp"
#include "core/levelset/level_set_impl.hpp"
#include "core/progress.hpp"

namespace cd {

using namespace levelset_detail;

namespace {

// The field type LevelSetAdvection samples: u(p, t) of the tool during one
// step, t ∈ [0, 1], in the grid's local frame (world = origin + local).
// Its transform is the grid's, so OpenVDB samples it at voxel coordinates.
// Each worker thread copies the field; a copy caches the tool position of
// the last time asked and counts the voxels where u ≠ 0, adding the count to
// the shared total when destroyed.
class ToolField {
 public:
  using ValueType = float;
  using VectorType = openvdb::math::Vec3<float>;

  ToolField(const openvdb::math::Transform& xform, const Eigen::Vector3d& origin, const VfTool& tool,
            const VfStep& step, std::atomic<std::int64_t>* touched)
      : xform_(&xform), origin_(origin), tool_(tool), step_(step), touched_(touched) {}
  ToolField(const ToolField& o)
      : xform_(o.xform_), origin_(o.origin_), tool_(o.tool_), step_(o.step_), touched_(o.touched_) {}
  ToolField& operator=(const ToolField&) = delete;
  ~ToolField() {
    if (count_ > 0) touched_->fetch_add(count_, std::memory_order_relaxed);
  }

  const openvdb::math::Transform& transform() const { return *xform_; }

  VectorType operator()(const openvdb::Vec3d& local, ValueType time) const {
    if (time != cached_time_) {
      cached_tool_ = vf_tool_at(tool_, step_, double(time));
      cached_time_ = time;
    }
    const Eigen::Vector3d p = origin_ + Eigen::Vector3d(local[0], local[1], local[2]);
    const Eigen::Vector3d u = vf_velocity(cached_tool_, step_, p);
    if (u.x() != 0.0 || u.y() != 0.0 || u.z() != 0.0) ++count_;
    return VectorType(float(u.x()), float(u.y()), float(u.z()));
  }
  VectorType operator()(const openvdb::Coord& ijk, ValueType time) const {
    return (*this)(xform_->indexToWorld(ijk), time);
  }

 private:
  const openvdb::math::Transform* xform_;
  Eigen::Vector3d origin_;
  VfTool tool_;
  VfStep step_;
  std::atomic<std::int64_t>* touched_;
  mutable float cached_time_ = NAN;
  mutable VfTool cached_tool_;
  mutable std::int64_t count_ = 0;
};

// Time chunks of a step: each moves no point more than about four voxels
// (a few CFL sub-steps); a cancel is checked between them and the local
// sub-grid is rebuilt for each.
int chunks_for(const VfTool& tool, const VfStep& step, double voxel) {
  VfOptions o;
  o.step_fraction = std::max(1e-6, 4.0 * voxel / (tool.r_outer - tool.r_inner));
  o.max_substeps = 100000;
  return std::max(1, vf_substeps(tool, step, o));
}

// Index-space box of every voxel within r2 (plus pad voxels) of the tool's
// centre at some time in [t0, t1] (the centre sampled finely enough that
// the arc between samples stays within one voxel of its chord).
openvdb::CoordBBox swept_box(const VfTool& tool, const VfStep& step, double t0, double t1,
                             const Eigen::Vector3d& origin, double h, double pad) {
  const Eigen::Vector3d c0 = vf_tool_at(tool, step, t0).center, c1 = vf_tool_at(tool, step, t1).center;
  const int samples = 2 + static_cast<int>(std::ceil((c1 - c0).norm() / h + 8.0 * std::abs(step.angle)));
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (int i = 0; i <= samples; ++i) {
    const Eigen::Vector3d c = vf_tool_at(tool, step, t0 + (t1 - t0) * i / samples).center - origin;
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c);
  }
  const double r = tool.r_outer + pad * h;
  openvdb::CoordBBox box;
  for (int k = 0; k < 3; ++k) {
    box.min()[k] = static_cast<int>(std::floor((lo[k] - r) / h));
    box.max()[k] = static_cast<int>(std::ceil((hi[k] + r) / h));
  }
  return box;
}

// The leaves of grid that meet outer (copied whole, with their inactive
// values) in a new grid of the same transform and background, interior
// tiles restored by a signed flood fill.
openvdb::FloatGrid::Ptr copy_region(const openvdb::FloatGrid& grid, const openvdb::CoordBBox& outer) {
  using LeafT = openvdb::FloatTree::LeafNodeType;
  openvdb::FloatGrid::Ptr sub = openvdb::FloatGrid::create(grid.background());
  sub->setTransform(grid.transform().copy());
  sub->setGridClass(openvdb::GRID_LEVEL_SET);
  const openvdb::Coord lo = outer.min() & ~(LeafT::DIM - 1), hi = outer.max();
  for (int i = lo.x(); i <= hi.x(); i += LeafT::DIM)
    for (int j = lo.y(); j <= hi.y(); j += LeafT::DIM)
      for (int k = lo.z(); k <= hi.z(); k += LeafT::DIM)
        if (const LeafT* leaf = grid.tree().probeConstLeaf(openvdb::Coord(i, j, k)))
          sub->tree().addLeaf(new LeafT(*leaf));
  openvdb::tools::signedFloodFill(sub->tree());
  return sub;
}

// Copies the values and active states of sub into grid for every voxel of
// inner that lies in a leaf of either grid.
void write_back(openvdb::FloatGrid& grid, const openvdb::FloatGrid& sub, const openvdb::CoordBBox& inner) {
  using LeafT = openvdb::FloatTree::LeafNodeType;
  openvdb::FloatGrid::Accessor acc = grid.getAccessor();
  openvdb::FloatGrid::ConstAccessor sacc = sub.getConstAccessor();
  const openvdb::Coord lo = inner.min() & ~(LeafT::DIM - 1), hi = inner.max();
  for (int i = lo.x(); i <= hi.x(); i += LeafT::DIM)
    for (int j = lo.y(); j <= hi.y(); j += LeafT::DIM)
      for (int k = lo.z(); k <= hi.z(); k += LeafT::DIM) {
        const openvdb::Coord o(i, j, k);
        if (!grid.tree().probeConstLeaf(o) && !sub.tree().probeConstLeaf(o)) continue;
        openvdb::CoordBBox cell = openvdb::CoordBBox::createCube(o, LeafT::DIM);
        cell.intersect(inner);
        for (auto it = cell.begin(); it; ++it) {
          const openvdb::Coord& ijk = *it;
          acc.setValue(ijk, sacc.getValue(ijk));
          acc.setActiveState(ijk, sacc.isValueOn(ijk));
        }
      }
  openvdb::tools::pruneLevelSet(grid.tree());
}

// Advects grid over the step's times [t0, t1] with OpenVDB's schemes.
int advect_grid(openvdb::FloatGrid& grid, const ToolField& field, double t0, double t1) {
  openvdb::tools::LevelSetAdvection<openvdb::FloatGrid, ToolField> advection(grid, field);
  advection.setSpatialScheme(openvdb::math::HJWENO5_BIAS);
  advection.setTemporalScheme(openvdb::math::TVD_RK3);
  advection.setTrackerSpatialScheme(openvdb::math::HJWENO5_BIAS);
  advection.setTrackerTemporalScheme(openvdb::math::TVD_RK1);
  return static_cast<int>(advection.advect(float(t0), float(t1)));
}

}  // namespace

LevelSetAdvectResult LevelSet::advect(VfTool& tool, const VfStep& step, Progress* progress,
                                      bool local) {
  validate_vf_tool(tool);
  validate_vf_step(step);
  LevelSetAdvectResult result;
  if (empty()) {
    tool = vf_tool_at(tool, step, 1.0);
    return result;
  }
  std::atomic<std::int64_t> touched{0};
  const double h = voxel_size();
  const int chunks = chunks_for(tool, step, h);
  openvdb::FloatGrid& grid = *impl_->grid;
  for (int c = 0; c < chunks; ++c) {
    if (progress) progress->check();
    const double t0 = double(c) / chunks, t1 = double(c + 1) / chunks;
    if (!local) {
      const ToolField field(grid.transform(), impl_->origin, tool, step, &touched);
      result.cfl_steps += advect_grid(grid, field, t0, t1);
      continue;
    }
    // Voxels that may change: within r2 of the tool plus the band and one
    // voxel (the renormalised distances next to the moved surface). The
    // sub-grid adds kMargin voxels beyond, so that what its cut faces do to
    // the renormalisation stays outside the part written back.
    constexpr double kMargin = 24.0;
    const openvdb::CoordBBox inner =
        swept_box(tool, step, t0, t1, impl_->origin, h, impl_->half_width + 1.0);
    openvdb::CoordBBox outer = inner;
    outer.expand(static_cast<int>(kMargin));
    openvdb::FloatGrid::Ptr sub = copy_region(grid, outer);
    {
      const ToolField field(sub->transform(), impl_->origin, tool, step, &touched);
      result.cfl_steps += advect_grid(*sub, field, t0, t1);
    }
    write_back(grid, *sub, inner);
  }
  result.voxels_touched = touched.load();
  tool = vf_tool_at(tool, step, 1.0);
  return result;
}

LevelSetAdvectResult LevelSet::advect(const VfStroke& stroke, Progress* progress) {
  VfTool tool = stroke.start;
  LevelSetAdvectResult total;
  const std::size_t n = stroke.steps.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (progress) {
      progress->check();
      progress->set(double(i) / double(n));
    }
    const LevelSetAdvectResult r = advect(tool, stroke.steps[i], progress);
    total.cfl_steps += r.cfl_steps;
    total.voxels_touched += r.voxels_touched;
  }
  if (progress) progress->set(1.0);
  return total;
}

}  // namespace cd
