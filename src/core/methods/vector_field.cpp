// Vector-field deformation (von Funck, Theisel, Seidel 2006): see the header.
#include "core/methods/vector_field.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/errors.hpp"
#include "core/progress.hpp"
#include "core/geometry.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace cd {

namespace {

// max over t of |d/dt (1 − smoothstep(t))| = 30·t²(1−t)² at t = 1/2.
constexpr double kMaxBlendSlope = 1.875;

bool finite3(const Eigen::Vector3d& v) { return v.allFinite(); }

std::string fmt(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

// The per-time constants of the field: what a0, b0 and their gradients need,
// precomputed once per tool position and shared by every vertex.
struct FieldFrame {
  VfToolKind kind;
  Eigen::Vector3d c;      // tool centre at this time
  double r1, r2, inv_band, r2sq, r1sq;
  Eigen::Vector3d d;      // Translate: the motion of the step
  Eigen::Vector3d axis;   // unit
  Eigen::Vector3d pivot;  // Rotate
  double theta = 0.0;     // Rotate: angle; Twist: kappa = angle / r2
  double b0_offset = 0.0; // Rotate: |â × (c − pivot)|², so that b0(c) = 0
};

FieldFrame make_frame(const VfTool& tool, const VfStep& step) {
  FieldFrame f;
  f.kind = tool.kind;
  f.c = tool.center;
  f.r1 = tool.r_inner;
  f.r2 = tool.r_outer;
  f.inv_band = 1.0 / (tool.r_outer - tool.r_inner);
  f.r1sq = f.r1 * f.r1;
  f.r2sq = f.r2 * f.r2;
  f.d = step.move;
  f.axis = tool.kind == VfToolKind::Translate ? Eigen::Vector3d::UnitZ() : tool.axis.normalized();
  f.pivot = tool.pivot_point();
  if (tool.kind == VfToolKind::Rotate) {
    f.theta = step.angle;
    f.b0_offset = f.axis.cross(f.c - f.pivot).squaredNorm();
  } else if (tool.kind == VfToolKind::Twist) {
    f.theta = step.angle / tool.r_outer;
  }
  return f;
}

// u = ∇(w a0) × ∇(w b0) = w² ∇a0×∇b0 + w ∇w × (a0 ∇b0 − b0 ∇a0).
inline Eigen::Vector3d eval_field(const FieldFrame& f, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = p - f.c;
  const double rsq = q.squaredNorm();
  if (rsq >= f.r2sq) return Eigen::Vector3d::Zero();

  // Inner part g_a × g_b and the blend part a0 g_b − b0 g_a.
  Eigen::Vector3d core, mix;
  switch (f.kind) {
    case VfToolKind::Translate:
      core = f.d;
      if (rsq <= f.r1sq) return core;
      mix = f.d.cross(q);  // a0 g_b − b0 g_a, independent of the choice of e1
      break;
    case VfToolKind::Rotate: {
      const Eigen::Vector3d qp = p - f.pivot;
      const Eigen::Vector3d perp = qp - f.axis.dot(qp) * f.axis;
      const Eigen::Vector3d gb = f.theta * perp;
      core = f.axis.cross(gb);
      if (rsq <= f.r1sq) return core;
      const double a0 = f.axis.dot(q);
      const double b0 = 0.5 * f.theta * (perp.squaredNorm() - f.b0_offset);
      mix = a0 * gb - b0 * f.axis;
      break;
    }
    case VfToolKind::Twist:
    default: {
      const double s = f.axis.dot(q);
      const Eigen::Vector3d perp = q - s * f.axis;
      const Eigen::Vector3d ga = s * f.axis;
      const Eigen::Vector3d gb = f.theta * perp;
      core = ga.cross(gb);
      if (rsq <= f.r1sq) return core;
      const double a0 = 0.5 * s * s;
      const double b0 = 0.5 * f.theta * perp.squaredNorm();
      mix = a0 * gb - b0 * ga;
      break;
    }
  }
  const double r = std::sqrt(rsq);
  const double t = (r - f.r1) * f.inv_band;
  const double w = 1.0 - t * t * t * (10.0 + t * (-15.0 + 6.0 * t));
  const double omt = 1.0 - t;
  const double dw_dr = -30.0 * t * t * omt * omt * f.inv_band;
  // ∇w = dw_dr · q / r (r > r1 ≥ 0 here, so r > 0).
  const Eigen::Vector3d grad_w = (dw_dr / r) * q;
  return (w * w) * core + w * grad_w.cross(mix);
}

// Bound of |u| over the ball |p − c| ≤ r2 for the step (per unit time).
double speed_bound(const VfTool& tool, const VfStep& step) {
  const double r2 = tool.r_outer;
  const double slope = kMaxBlendSlope / (tool.r_outer - tool.r_inner);
  switch (tool.kind) {
    case VfToolKind::Translate:
      return step.move.norm() * (1.0 + slope * r2);
    case VfToolKind::Rotate: {
      const Eigen::Vector3d a = tool.axis.normalized();
      const double D = a.cross(tool.center - tool.pivot_point()).norm();
      const double rho = D + r2;
      const double th = std::abs(step.angle);
      return th * (rho + slope * (r2 * rho + 0.5 * (2.0 * D * r2 + r2 * r2)));
    }
    case VfToolKind::Twist:
    default: {
      const double th = std::abs(step.angle);
      return th * r2 * (1.0 + slope * r2);
    }
  }
}

bool is_zero_step(const VfTool& tool, const VfStep& step) {
  return tool.kind == VfToolKind::Translate ? step.move.squaredNorm() == 0.0 : step.angle == 0.0;
}

}  // namespace

std::string_view vf_tool_kind_name(VfToolKind kind) {
  switch (kind) {
    case VfToolKind::Translate: return "translate";
    case VfToolKind::Rotate: return "bend";
    case VfToolKind::Twist: return "twist";
  }
  return "translate";
}

VfToolKind parse_vf_tool_kind(std::string_view name) {
  if (name == "translate") return VfToolKind::Translate;
  if (name == "bend" || name == "rotate") return VfToolKind::Rotate;
  if (name == "twist") return VfToolKind::Twist;
  throw InvalidInput("Unknown vector-field tool '" + std::string(name) +
                     "': use translate, bend or twist.");
}

void validate_vf_tool(const VfTool& tool) {
  if (!finite3(tool.center))
    throw InvalidInput("The vector-field tool's centre has a NaN or infinite coordinate.");
  if (!std::isfinite(tool.r_inner) || !std::isfinite(tool.r_outer))
    throw InvalidInput("The vector-field tool's radii must be finite numbers.");
  if (tool.r_inner < 0.0)
    throw InvalidInput("The vector-field tool's inner radius is negative (" + fmt(tool.r_inner) +
                       "); it must be 0 or more.");
  if (!(tool.r_outer > tool.r_inner))
    throw InvalidInput("The vector-field tool's outer radius (" + fmt(tool.r_outer) +
                       ") must be larger than its inner radius (" + fmt(tool.r_inner) + ").");
  if (tool.kind != VfToolKind::Translate) {
    if (!finite3(tool.axis))
      throw InvalidInput("The vector-field tool's axis has a NaN or infinite component.");
    if (!(tool.axis.norm() > 1e-12))
      throw InvalidInput("The vector-field tool's axis is the zero vector; give a direction.");
    if (tool.pivot.hasNaN() == false && !finite3(tool.pivot))
      throw InvalidInput("The vector-field tool's pivot has an infinite coordinate.");
  }
}

void validate_vf_step(const VfStep& step) {
  if (!finite3(step.move) || !std::isfinite(step.angle))
    throw InvalidInput("The vector-field stroke step has a NaN or infinite motion.");
}

Eigen::Vector3d vf_velocity(const VfTool& tool, const VfStep& step, const Eigen::Vector3d& p) {
  return eval_field(make_frame(tool, step), p);
}

Eigen::Vector2d vf_potentials(const VfTool& tool, const VfStep& step, const Eigen::Vector3d& p) {
  const FieldFrame f = make_frame(tool, step);
  const Eigen::Vector3d q = p - f.c;
  const double r = q.norm();
  if (r >= f.r2) return Eigen::Vector2d::Zero();
  double w = 1.0;
  if (r > f.r1) {
    const double t = (r - f.r1) * f.inv_band;
    w = 1.0 - t * t * t * (10.0 + t * (-15.0 + 6.0 * t));
  }
  double a0 = 0.0, b0 = 0.0;
  switch (f.kind) {
    case VfToolKind::Translate: {
      Eigen::Vector3d e1 = Eigen::Vector3d::Zero();
      if (f.d.squaredNorm() > 0.0) {
        Eigen::Index k;
        f.d.cwiseAbs().minCoeff(&k);
        e1 = f.d.cross(Eigen::Vector3d::Unit(k)).normalized();
      }
      a0 = e1.dot(q);
      b0 = f.d.cross(e1).dot(q);
      break;
    }
    case VfToolKind::Rotate: {
      const Eigen::Vector3d qp = p - f.pivot;
      a0 = f.axis.dot(q);
      b0 = 0.5 * f.theta * ((qp - f.axis.dot(qp) * f.axis).squaredNorm() - f.b0_offset);
      break;
    }
    case VfToolKind::Twist: {
      const double s = f.axis.dot(q);
      a0 = 0.5 * s * s;
      b0 = 0.5 * f.theta * (q - s * f.axis).squaredNorm();
      break;
    }
  }
  return Eigen::Vector2d(w * a0, w * b0);
}

VfTool vf_tool_at(const VfTool& tool, const VfStep& step, double t) {
  VfTool out = tool;
  switch (tool.kind) {
    case VfToolKind::Translate:
      out.center = tool.center + t * step.move;
      break;
    case VfToolKind::Rotate:
      if (tool.has_pivot()) {
        const Eigen::AngleAxisd rot(t * step.angle, tool.axis.normalized());
        out.center = tool.pivot + rot * (tool.center - tool.pivot);
      }
      break;
    case VfToolKind::Twist:
      break;
  }
  return out;
}

int vf_substeps(const VfTool& tool, const VfStep& step, const VfOptions& options) {
  if (is_zero_step(tool, step)) return 0;
  if (options.substeps > 0) return options.substeps;
  const double band = tool.r_outer - tool.r_inner;
  const double frac = options.step_fraction > 0.0 ? options.step_fraction : 0.2;
  const double n = std::ceil(speed_bound(tool, step) / (frac * band));
  if (!(n >= 1.0)) return 1;
  return static_cast<int>(std::min<double>(n, std::max(1, options.max_substeps)));
}

VfStepResult apply_stroke_step(MatrixX3d& V, VfTool& tool, const VfStep& step,
                               const VfOptions& options, std::vector<int>* moved_indices) {
  validate_vf_tool(tool);
  validate_vf_step(step);
  if (moved_indices) moved_indices->clear();
  VfStepResult result;
  const int n = vf_substeps(tool, step, options);
  if (n == 0) return result;
  result.substeps = n;

  // Tool positions at every half substep: frames[2k] at t = k/n, frames[2k+1]
  // at t = (k + 1/2)/n.
  std::vector<FieldFrame> frames(2 * n + 1);
  for (int k = 0; k <= 2 * n; ++k)
    frames[k] = make_frame(vf_tool_at(tool, step, 0.5 * k / n), step);

  // Bounding sphere of every tool ball during the step. A vertex outside it
  // sees u = 0 at all times, so it never moves: skip it before any evaluation.
  Eigen::Vector3d bc = tool.center;
  double br = tool.r_outer;
  if (tool.kind == VfToolKind::Translate) {
    bc = tool.center + 0.5 * step.move;
    br += 0.5 * step.move.norm();
  } else if (tool.kind == VfToolKind::Rotate && tool.has_pivot()) {
    const double D = tool.axis.normalized().cross(tool.center - tool.pivot).norm();
    br += D * std::min(std::abs(step.angle), 2.0);
  }
  const double br_sq = br * br;
  std::vector<int> cand;
  cand.reserve(256);
  const int nv = static_cast<int>(V.rows());
  for (int i = 0; i < nv; ++i) {
    const double dx = V(i, 0) - bc.x(), dy = V(i, 1) - bc.y(), dz = V(i, 2) - bc.z();
    if (dx * dx + dy * dy + dz * dz < br_sq) cand.push_back(i);
  }
  result.candidates = static_cast<int>(cand.size());

  const double h = 1.0 / n;
  const int nc = static_cast<int>(cand.size());
  std::vector<unsigned char> changed(cand.size(), 0);
#ifdef _OPENMP
  const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
#endif
  // Each vertex follows its own path line through all substeps: no barrier
  // per substep. Work per vertex varies (early exits), hence dynamic chunks.
  // Threads only when there is enough work (~0.3 ms serial) to pay for
  // waking them: a parallel region costs far more than a small step when
  // the cores are shared with other processes.
  const long work = static_cast<long>(nc) * n;
#pragma omp parallel for schedule(dynamic, 64) if (work > 8192) num_threads(threads)
  for (int j = 0; j < nc; ++j) {
    const int i = cand[j];
    const Eigen::Vector3d p0 = V.row(i).transpose();
    Eigen::Vector3d p = p0;
    for (int k = 0; k < n; ++k) {
      const FieldFrame& f0 = frames[2 * k];
      const FieldFrame& fm = frames[2 * k + 1];
      const FieldFrame& f1 = frames[2 * k + 2];
      // eval_field returns 0 at once beyond r2, so points the tool has not
      // reached yet (or has left) cost three subtractions per stage.
      const Eigen::Vector3d k1 = eval_field(f0, p);
      const Eigen::Vector3d k2 = eval_field(fm, p + 0.5 * h * k1);
      const Eigen::Vector3d k3 = eval_field(fm, p + 0.5 * h * k2);
      const Eigen::Vector3d k4 = eval_field(f1, p + h * k3);
      p += (h / 6.0) * (k1 + 2.0 * (k2 + k3) + k4);
    }
    if (p != p0) {
      V.row(i) = p.transpose();
      changed[j] = 1;
    }
  }
  for (int j = 0; j < nc; ++j) {
    if (!changed[j]) continue;
    ++result.moved;
    if (moved_indices) moved_indices->push_back(cand[j]);
  }
  tool = vf_tool_at(tool, step, 1.0);
  return result;
}

VfStepResult apply_stroke(MatrixX3d& V, const VfStroke& stroke, const VfOptions& options) {
  VfTool tool = stroke.start;
  VfStepResult total;
  std::vector<unsigned char> ever(V.rows(), 0);
  std::vector<int> moved;
  for (const VfStep& step : stroke.steps) {
    const VfStepResult r = apply_stroke_step(V, tool, step, options, &moved);
    total.substeps += r.substeps;
    total.candidates = std::max(total.candidates, r.candidates);
    for (int i : moved) ever[i] = 1;
  }
  for (unsigned char e : ever) total.moved += e;
  return total;
}

void apply_strokes(MatrixX3d& V, const std::vector<VfStroke>& strokes, Progress* progress) {
  for (const VfStroke& st : strokes) {
    if (progress) progress->check();
    apply_stroke(V, st);
  }
}

VfStroke make_uniform_stroke(const VfTool& tool, const VfStep& total, int n_steps) {
  if (n_steps < 1) throw InvalidInput("A vector-field stroke needs at least one step.");
  VfStroke stroke{tool, {}};
  VfStep step{total.move / n_steps, total.angle / n_steps};
  stroke.steps.assign(n_steps, step);
  return stroke;
}

double vf_ring_angle(const VfTool& tool, const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  const double len = tool.axis.norm();
  if (!(len > 0.0)) return 0.0;
  const Eigen::Vector3d a = tool.axis / len;
  const Eigen::Vector3d c = tool.pivot_point();
  Eigen::Vector3d u = from - c, v = to - c;
  u -= a.dot(u) * a;
  v -= a.dot(v) * a;
  const double eps = 1e-12 * std::max(1.0, tool.r_outer);
  if (u.norm() <= eps || v.norm() <= eps) return 0.0;
  return std::atan2(a.dot(u.cross(v)), u.dot(v));
}

double mesh_volume(const MatrixX3d& V, const MatrixX3i& F) { return signed_volume(V, F); }

double volume_drift(double v0, double v) { return v0 == 0.0 ? 0.0 : (v - v0) / std::abs(v0); }

}  // namespace cd
