#pragma once
// Implicit surfaces moved by the vector-field tools: a surface S = {g = 0}
// carried by a velocity u satisfies the level-set equation
//     ∂g/∂t + u·∇g = 0
// (Osher and Sethian 1988; Osher and Fedkiw, "Level Set Methods and Dynamic
// Implicit Surfaces", 2003). With the divergence-free fields of
// core/methods/vector_field.hpp (von Funck et al. 2006) this is volume-aware
// sculpting that never tangles and needs no remeshing: the surface is
// re-extracted from the grid after every step, so long strokes that would
// stretch a mesh's triangles to slivers stay clean.
//
// The volume is an OpenVDB narrow-band signed-distance grid (negative
// inside, `half_width` voxels on each side of the surface). Advection is
// OpenVDB's LevelSetAdvection with the tool's analytic velocity
// (cd::vf_velocity) sampled at every active voxel: fifth-order HJ-WENO
// upwind gradients (HJWENO5_BIAS) and third-order TVD Runge–Kutta in time,
// OpenVDB's most accurate combination (its default is TVD-RK2); the time
// step is CFL-limited (dt ≤ CFL·h / max|u|, CFL = 1/√3 for TVD-RK3, u
// sampled at every active voxel at the start of the sub-step), and the
// narrow band is re-tracked and renormalised (|∇g| = 1, HJ-WENO5
// gradients, TVD-RK1 pseudo-time, OpenVDB's LevelSetTracker) after every CFL
// sub-step, so the grid stays a distance field.
//
// The OpenVDB types stay behind a pimpl: including this header pulls in
// Eigen only.
//
// Limits: the flow preserves volume exactly, but the discrete advection does
// not conserve it exactly: the error is of the order of the voxel size times
// the area swept by high curvature (see the README's "Level sets" figures).
// Detail thinner than about two voxels is lost at voxelisation.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/methods/vector_field.hpp"
#include "core/types.hpp"

namespace cd {

class Progress;

// Voxel size when none is given: 1/256 of the bounding-box diagonal.
constexpr double kDefaultVoxelsPerDiagonal = 256.0;

// A metaball: a Wyvill-style blob with the field f(p) = (1 − |p − c|²/R²)³
// for |p − c| < R, 0 beyond. A sum of metaballs encloses {Σ f ≥ threshold}.
struct Metaball {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 1.0;
};

// Counts of the advection of one step or stroke.
struct LevelSetAdvectResult {
  int cfl_steps = 0;             // CFL-limited sub-steps (each renormalised)
  std::int64_t voxels_touched = 0;  // active voxels where |u| > 0, summed over sub-steps
};

struct LevelSetOptions {
  double half_width = 3.0;  // narrow band half-width, in voxels (≥ 2)
};

// A narrow-band signed-distance grid of an implicit surface. Copyable (a
// deep copy: the editor's undo snapshot), movable.
class LevelSet {
 public:
  LevelSet();
  ~LevelSet();
  LevelSet(const LevelSet& other);
  LevelSet& operator=(const LevelSet& other);
  LevelSet(LevelSet&&) noexcept;
  LevelSet& operator=(LevelSet&&) noexcept;

  // Voxelises the triangle mesh (V #V by 3, F #F by 3, outward faces) with
  // openvdb::tools::meshToLevelSet. The sign comes from OpenVDB's
  // inside/outside flood fill, which needs a closed surface: when the mesh
  // has boundary edges the result is built anyway and `warnings` receives a
  // sentence naming how many edges are open and that the sign near them may
  // be wrong (without `warnings`, a non-closed mesh is refused with
  // InvalidInput). Throws InvalidInput for an empty mesh, a non-finite or
  // non-positive voxel size, SolverError when the estimated grid exceeds
  // cd::memory_budget() (before allocating).
  static LevelSet from_mesh(const MatrixX3d& V, const MatrixX3i& F, double voxel,
                            std::vector<std::string>* warnings = nullptr,
                            const LevelSetOptions& options = {});
  // Exact signed distance of a sphere.
  static LevelSet sphere(const Eigen::Vector3d& center, double radius, double voxel,
                         const LevelSetOptions& options = {});
  // Exact signed distance of a torus: major radius R about `axis` through
  // center, tube radius r < R.
  static LevelSet torus(const Eigen::Vector3d& center, const Eigen::Vector3d& axis, double R,
                        double r, double voxel, const LevelSetOptions& options = {});
  // The surface Σ f_i = threshold of a sum of metaballs (0 < threshold < 1),
  // sampled on the grid and rebuilt as a signed distance.
  static LevelSet metaballs(const std::vector<Metaball>& balls, double threshold, double voxel,
                            const LevelSetOptions& options = {});

  bool empty() const;
  double voxel_size() const;
  std::int64_t active_voxels() const;
  double memory_bytes() const;
  // Signed distance at p (trilinear in the grid; ±half_width·voxel far away).
  double value(const Eigen::Vector3d& p) const;
  // World-space bounds of the active voxels (min, max); zero box when empty.
  void bounds(Eigen::Vector3d& lo, Eigen::Vector3d& hi) const;

  // The zero level set as a triangle mesh (outward, counter-clockwise), by
  // openvdb::tools::volumeToMesh: adaptivity 0 gives the uniform quad mesh
  // (each quad split along its shorter diagonal), up to 1 merges flat areas
  // into larger polygons (fewer triangles). cleanup > 0 then runs that many
  // rounds of angle-improving edge flips and tangential relaxation with
  // projection back on the zero set (after welding vertices closer than
  // h/5), which removes the slivers dual contouring leaves; 0 returns
  // OpenVDB's polygons as they are. Vout #V by 3, Fout #F by 3.
  void extract(MatrixX3d& Vout, MatrixX3i& Fout, double adaptivity = 0.0, int cleanup = 4) const;

  // Moves the surface by the tool's velocity while the tool performs step
  // (the same time-dependent field as apply_stroke_step, t ∈ [0, 1]), then
  // advances tool. CFL-limited sub-steps, renormalised after each. With
  // progress, checks for a cancel between sub-steps (throws Cancelled; the
  // grid then holds the sub-steps done). Throws InvalidInput on an invalid
  // tool or step. local (the default) advects only a sub-grid around the
  // tool's swept sphere (the field is zero elsewhere) and writes back the
  // voxels that can change; false advects the whole grid (slower, the same
  // surface: the tests compare both).
  LevelSetAdvectResult advect(VfTool& tool, const VfStep& step, Progress* progress = nullptr,
                              bool local = true);
  // Replays a whole stroke (every step in order) from stroke.start. With
  // progress: the fraction of steps done, and a cancel check between steps.
  LevelSetAdvectResult advect(const VfStroke& stroke, Progress* progress = nullptr);

  struct Impl;
  Impl& impl() { return *impl_; }
  const Impl& impl() const { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

// Estimated peak bytes of voxelising a surface of the given area with the
// given voxel size and narrow band (what from_mesh checks against the
// memory budget): the active band and OpenVDB's intermediate grids.
double level_set_bytes_estimate(double area, double voxel, double half_width = 3.0);

// Edges used by exactly one triangle of F (an open boundary); 0 for a closed mesh.
int count_boundary_edges(const MatrixX3i& F);

}  // namespace cd
