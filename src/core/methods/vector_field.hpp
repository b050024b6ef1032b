#pragma once
// Vector-field based shape deformation (von Funck, Theisel, Seidel, "Vector
// Field Based Shape Deformations", SIGGRAPH 2006).
//
// A tool is a sphere around a centre c with an inner radius r1 and an outer
// radius r2. While the tool moves, it defines a divergence-free velocity field
//     u = ∇a × ∇b,   a = w(r)·a0,  b = w(r)·b0,   r = |p − c|,
// where w = 1 inside r1, w = 0 beyond r2 and w falls off smoothly in between
// (quintic smoothstep, C² at both radii, so u is C¹ everywhere). Since
// div(∇a × ∇b) = 0 identically, the flow preserves volume and, being the flow
// of a C¹ field, never makes the surface intersect itself. Every mesh vertex
// is moved along its path line with fourth-order Runge–Kutta, with substeps
// small against r2 − r1. Inside r1 the motion is rigid (translate, rotate) or
// a pure twist; beyond r2 nothing moves.
//
// Tools (q = p − c, â the unit axis):
//   Translate by d:  a0, b0 chosen so that ∇a0 × ∇b0 = d (a0 = e1·q,
//                    b0 = (d × e1)·q for any unit e1 ⟂ d; u does not depend
//                    on e1). The tool centre moves with the inner region.
//   Rotate by θ about the axis â through pivot (the paper's "bend"):
//                    a0 = â·q, b0 = θ/2·(|â × (p − pivot)|² − |â × (c − pivot)|²),
//                    so ∇a0 × ∇b0 = θ·â × (p − pivot): a rigid rotation. The
//                    centre rotates about the pivot with the inner region.
//   Twist by θ about the axis â through c:
//                    a0 = (â·q)²/2, b0 = κ/2·|â × q|², κ = θ / r2, so
//                    ∇a0 × ∇b0 = κ (â·q) â × q: the cross-section at axial
//                    offset s turns by κ·s (by ±θ at s = ±r2, before the
//                    blend). The centre stays.
// The paper blends with the quartic b(t) = 4t³ − 3t⁴, which is C² at r1 but
// only C¹ at r2 (so u is only C⁰ there); the quintic keeps the field C¹ across
// r2 too, which is what the existence/uniqueness argument of the path lines
// and RK4's accuracy want.
//
// Per-frame use during a drag (the editor's "Vector field" mode):
//
//   // mouse down on the surface at hit point h:
//   cd::VfTool tool;  tool.kind = cd::VfToolKind::Translate;  tool.center = h;
//   tool.r_inner = 0.05 * diag;  tool.r_outer = 0.12 * diag;
//   cd::validate_vf_tool(tool);                       // throws InvalidInput
//   MatrixX3d undo_copy = V;                          // the editor's undo snapshot
//   cd::VfStroke stroke{tool, {}};                    // recorded for sessions
//   double v0 = cd::mesh_volume(V, F);                // readout at stroke start
//   // every frame while dragging (translate: the new cursor point on the drag
//   // plane; rotate/twist: the angle swept on the ring since the last frame):
//   cd::VfStep step = cd::VfStep::translate(cursor - tool.center);
//   //   or: cd::VfStep::rotate(cd::vf_ring_angle(tool, last_ring_hit, ring_hit))
//   cd::VfStepResult res = cd::apply_stroke_step(V, tool, step);    // moves V, advances tool
//   stroke.steps.push_back(step);
//   if (res.moved > 0) { mark positions dirty; recompute normals; }
//   double drift = cd::volume_drift(v0, cd::mesh_volume(V, F));     // e.g. "+0.002 %"
//   // mouse up: push {undo_copy, stroke} on the undo stack. Replay (sessions,
//   // headless): cd::apply_stroke(V, stroke) gives the same positions.
//
// Cost: one pass of sphere tests over all vertices per step, then RK4 only for
// the vertices the tool's swept sphere can reach, threads over those (OpenMP).
// On armadillo (26,002 vertices) a typical drag step (r2 = 10% of the box
// diagonal, the tool moved by 5% of r2) costs ~0.2 ms (bench_vector_field).
//
// Limits: the flow keeps the volume of every region exactly, but a triangle
// mesh only samples the deformed surface at its vertices. Where the shell is
// stretched hard (a rigid core r1 > 0 pulled farther than about r2) the
// triangles get several times longer, the measured volume drifts (0.3% for a
// 2·r2 pull with r1 = r2/2 on armadillo, falling with the edge length) and a
// coarse mesh can fold. Topology never changes (no adaptive refinement), so
// undo is a copy of V and OBJ export keeps the file's layout.
#include <Eigen/Core>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "core/types.hpp"

namespace cd {

class Progress;

enum class VfToolKind { Translate, Rotate, Twist };

// "translate", "bend" (rotate), "twist".
std::string_view vf_tool_kind_name(VfToolKind kind);
// Accepts "translate", "bend", "rotate", "twist"; throws InvalidInput otherwise.
VfToolKind parse_vf_tool_kind(std::string_view name);

// The tool's state: where it is now. apply_stroke_step advances center (and
// for Rotate with a pivot off the centre, rotates it about the pivot).
struct VfTool {
  VfToolKind kind = VfToolKind::Translate;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // c: centre of both spheres
  double r_inner = 0.5;                             // r1 ≥ 0: rigid region
  double r_outer = 1.0;                             // r2 > r1: support of the field
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // Rotate/Twist: rotation axis (any length ≠ 0)
  // Rotate: a point of the rotation axis; NaN (the default) means the centre.
  Eigen::Vector3d pivot = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());

  bool has_pivot() const { return !pivot.hasNaN(); }
  Eigen::Vector3d pivot_point() const { return has_pivot() ? pivot : center; }
};

// One step of a drag: the motion of the tool's inner region during the step.
// Translate reads move; Rotate and Twist read angle (radians, right-handed
// about tool.axis).
struct VfStep {
  Eigen::Vector3d move = Eigen::Vector3d::Zero();
  double angle = 0.0;

  static VfStep translate(const Eigen::Vector3d& d) { return {d, 0.0}; }
  static VfStep rotate(double radians) { return {Eigen::Vector3d::Zero(), radians}; }
};

// A recorded stroke: the tool as it was when the stroke began and the ordered
// steps. Replaying it from the same positions gives the same result.
struct VfStroke {
  VfTool start;
  std::vector<VfStep> steps;
};

struct VfOptions {
  // RK4 substeps per step; 0 chooses them so that no point moves more than
  // step_fraction·(r2 − r1) in one substep (from a bound of |u| over the
  // sphere, which includes the blend's gradient). At 0.2, positions after a
  // 1.5·r2 stroke on armadillo are within 2e-6·r2 of a 40× finer integration
  // for every tool and r1/r2 in {0, 0.5, 0.8}; 0.05 gives 2e-8.
  int substeps = 0;
  double step_fraction = 0.2;
  int max_substeps = 100000;  // guards against absurd motions (the step still completes)
  int threads = 0;            // 0: OpenMP's default
};

struct VfStepResult {
  int moved = 0;       // vertices whose position changed
  int candidates = 0;  // vertices inside the swept bounding sphere (integrated)
  int substeps = 0;    // RK4 substeps used
};

// Throws InvalidInput (one sentence) when the tool is unusable: non-finite
// centre/radii/axis/pivot, r_inner < 0, r_outer <= r_inner, zero axis for
// Rotate/Twist.
void validate_vf_tool(const VfTool& tool);
// Throws InvalidInput when the step has NaN or infinite components.
void validate_vf_step(const VfStep& step);

// The velocity field of the tool (at its current centre) for a step whose
// whole motion is `step`, so that integrating over t ∈ [0, 1] while the tool
// moves performs the step. Exactly zero for |p − c| ≥ r2. Evaluated from the
// analytic gradients of a and b (no finite differences). Precondition: tool valid.
Eigen::Vector3d vf_velocity(const VfTool& tool, const VfStep& step, const Eigen::Vector3d& p);

// The two scalar potentials (a, b) = (w·a0, w·b0) at p whose gradients give
// vf_velocity = ∇a × ∇b; for tests and for drawing iso-surfaces. For
// Translate, e1 is the unit vector ⟂ move built from move's smallest
// component (u does not depend on that choice). Zero beyond r2.
Eigen::Vector2d vf_potentials(const VfTool& tool, const VfStep& step, const Eigen::Vector3d& p);

// The tool after the fraction t ∈ [0, 1] of the step (centre moved/rotated).
VfTool vf_tool_at(const VfTool& tool, const VfStep& step, double t);

// The number of RK4 substeps the step needs under options (≥ 1 for a non-zero
// step, 0 for a zero step).
int vf_substeps(const VfTool& tool, const VfStep& step, const VfOptions& options = {});

// Moves every row of V (#V by 3) along the path lines of the time-dependent
// field while the tool performs step, RK4 with vf_substeps() substeps; then
// advances tool to its position after the step. Rows farther than r2 from
// every tool position of the step are not touched (cheap bounding-sphere test
// before any evaluation). If moved_indices is given, it receives the indices
// of the rows that changed, ascending. Throws InvalidInput on an invalid tool
// or step (V untouched).
VfStepResult apply_stroke_step(MatrixX3d& V, VfTool& tool, const VfStep& step,
                               const VfOptions& options = {},
                               std::vector<int>* moved_indices = nullptr);

// Replays a stroke from stroke.start on V; returns the total of moved
// (vertices moved by at least one step, counted once) and substeps.
VfStepResult apply_stroke(MatrixX3d& V, const VfStroke& stroke, const VfOptions& options = {});

// Replays strokes in order on V (the session's replay after the cage
// deformation). With progress, checks for a cancel before each stroke
// (throws Cancelled; V then holds the strokes replayed so far).
void apply_strokes(MatrixX3d& V, const std::vector<VfStroke>& strokes, Progress* progress = nullptr);

// A stroke that performs `total` in n_steps equal steps (the command line's
// --steps): translate total.move, or rotate/twist total.angle.
VfStroke make_uniform_stroke(const VfTool& tool, const VfStep& total, int n_steps);

// For a bend/twist drag on the ring: the signed angle (radians, right-handed
// about tool.axis) from `from` to `to`, both projected on the plane through
// the tool's pivot point perpendicular to the axis. 0 when either projection
// is (nearly) at the axis. Feed it to VfStep::rotate every frame.
double vf_ring_angle(const VfTool& tool, const Eigen::Vector3d& from, const Eigen::Vector3d& to);

// Enclosed volume of the closed mesh (V #V by 3, F #F by 3), for the editor's
// readout: cd::signed_volume (positive for outward faces).
double mesh_volume(const MatrixX3d& V, const MatrixX3i& F);
// Relative change (v − v0) / |v0|; 0 when v0 is 0.
double volume_drift(double v0, double v);

}  // namespace cd
