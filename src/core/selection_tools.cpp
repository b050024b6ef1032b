#include "core/selection_tools.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <unordered_map>

#include "core/errors.hpp"
#include "core/geometry.hpp"

namespace cd {

std::string falloff_name(Falloff f) {
  switch (f) {
    case Falloff::Smooth: return "smooth";
    case Falloff::Cosine: return "cosine";
    case Falloff::Linear: return "linear";
  }
  return "smooth";
}

Falloff parse_falloff(const std::string& name) {
  if (name == "smooth") return Falloff::Smooth;
  if (name == "cosine") return Falloff::Cosine;
  if (name == "linear") return Falloff::Linear;
  throw InvalidInput("unknown falloff '" + name + "'; choose smooth, cosine or linear.");
}

double falloff_weight(double d, double r, Falloff f) {
  if (d <= 0) return 1.0;
  if (r <= 0 || d >= r) return 0.0;
  const double x = d / r;
  switch (f) {
    case Falloff::Smooth: {
      const double s = 1.0 - x * x;
      return s * s;
    }
    case Falloff::Cosine: return 0.5 * (1.0 + std::cos(std::numbers::pi * x));
    case Falloff::Linear: return 1.0 - x;
  }
  return 0.0;
}

Eigen::VectorXd soft_selection_weights(const MatrixX3d& points, const std::vector<int>& selected,
                                       double radius, Falloff falloff) {
  if (!(radius >= 0))
    throw InvalidInput("the falloff radius must be zero or positive (got " +
                       std::to_string(radius) + ").");
  const int n = int(points.rows());
  for (int s : selected)
    if (s < 0 || s >= n)
      throw InvalidInput("selected point " + std::to_string(s) + " does not exist; the control has " +
                         std::to_string(n) + " points.");
  Eigen::VectorXd w = Eigen::VectorXd::Zero(n);
  if (selected.empty()) return w;
#pragma omp parallel for schedule(static) if (n > 4096)
  for (int i = 0; i < n; ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (int s : selected) best = std::min(best, (points.row(i) - points.row(s)).squaredNorm());
    w[i] = falloff_weight(std::sqrt(best), radius, falloff);
  }
  for (int s : selected) w[s] = 1.0;
  return w;
}

void apply_weighted_transform(MatrixX3d& points, const MatrixX3d& start, const Eigen::VectorXd& w,
                              const Eigen::Affine3d& delta) {
  if (start.rows() != w.size())
    throw InvalidInput("the weights have " + std::to_string(w.size()) + " entries for " +
                       std::to_string(start.rows()) + " points.");
  points.resize(start.rows(), 3);
  for (int i = 0; i < start.rows(); ++i) {
    const Eigen::Vector3d p = start.row(i).transpose();
    points.row(i) = (p + w[i] * (delta * p - p)).transpose();
  }
}

Eigen::Vector3d reflect(const Eigen::Vector3d& p, int axis, double plane) {
  Eigen::Vector3d q = p;
  q[axis] = 2.0 * plane - p[axis];
  return q;
}

double mirror_plane_center(const MatrixX3d& points, int axis) {
  if (points.rows() == 0) return 0.0;
  return 0.5 * (points.col(axis).minCoeff() + points.col(axis).maxCoeff());
}

MirrorMap shape_mirror_pairs(const MatrixX3d& points, int axis) {
  if (axis < 0 || axis > 2)
    throw InvalidInput("the mirror axis must be X, Y or Z (0, 1 or 2), got " + std::to_string(axis) + ".");
  const double diagonal = points.rows() > 0 ? bounding_box(points).diagonal() : 0.0;
  return find_mirror_pairs(points, axis, mirror_plane_center(points, axis), 1e-4 * std::max(1e-12, diagonal));
}

std::string MirrorMap::report() const {
  const char* names = "XYZ";
  if (unpaired.empty())
    return "every point has a mirror partner across " + std::string(1, names[axis]) + ".";
  std::string list;
  for (std::size_t i = 0; i < unpaired.size() && i < 10; ++i)
    list += (i ? ", " : "") + std::to_string(unpaired[i]);
  if (unpaired.size() > 10) list += ", ...";
  return std::to_string(unpaired.size()) + " of " + std::to_string(partner.size()) +
         " points have no mirror partner across " + std::string(1, names[axis]) + " (tolerance " +
         std::to_string(tolerance) + "): " + list + "; their edits are not mirrored.";
}

MirrorMap find_mirror_pairs(const MatrixX3d& points, int axis, double plane, double tolerance) {
  if (axis < 0 || axis > 2)
    throw InvalidInput("the mirror axis must be X, Y or Z (0, 1 or 2), got " + std::to_string(axis) + ".");
  if (!(tolerance > 0))
    throw InvalidInput("the mirror tolerance must be positive (got " + std::to_string(tolerance) + ").");
  const int n = int(points.rows());
  MirrorMap map;
  map.axis = axis;
  map.plane = plane;
  map.tolerance = tolerance;
  map.partner.assign(n, -1);

  // Hash points into cells of size tolerance; a reflection's match lies in
  // one of the 27 cells around it.
  auto key = [&](const Eigen::Vector3d& p, int dx, int dy, int dz) {
    const std::int64_t x = std::int64_t(std::floor(p[0] / tolerance)) + dx;
    const std::int64_t y = std::int64_t(std::floor(p[1] / tolerance)) + dy;
    const std::int64_t z = std::int64_t(std::floor(p[2] / tolerance)) + dz;
    return (x * 73856093) ^ (y * 19349663) ^ (z * 83492791);
  };
  std::unordered_multimap<std::int64_t, int> cells;
  cells.reserve(std::size_t(n) * 2);
  for (int i = 0; i < n; ++i) cells.emplace(key(points.row(i).transpose(), 0, 0, 0), i);

  std::vector<int> nearest(n, -1);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = points.row(i).transpose();
    if (std::abs(p[axis] - plane) <= tolerance) {
      nearest[i] = i;
      continue;
    }
    const Eigen::Vector3d q = reflect(p, axis, plane);
    double best = tolerance * tolerance;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          auto [b, e] = cells.equal_range(key(q, dx, dy, dz));
          for (auto it = b; it != e; ++it) {
            const int j = it->second;
            if (j == i) continue;
            const double d2 = (points.row(j).transpose() - q).squaredNorm();
            if (d2 <= best) {
              best = d2;
              nearest[i] = j;
            }
          }
        }
  }
  for (int i = 0; i < n; ++i) {
    const int j = nearest[i];
    if (j == i) {
      map.partner[i] = i;
      ++map.on_plane;
    } else if (j >= 0 && nearest[j] == i) {
      map.partner[i] = j;
    } else {
      map.unpaired.push_back(i);
    }
  }
  return map;
}

void mirror_edit(MatrixX3d& points, const MirrorMap& map, const std::vector<int>& edited) {
  if (map.partner.size() != std::size_t(points.rows()))
    throw InvalidInput("the mirror map was made for " + std::to_string(map.partner.size()) +
                       " points but the control has " + std::to_string(points.rows()) +
                       "; find the mirror pairs again.");
  std::vector<char> done(points.rows(), 0);
  for (int i : edited) {
    if (i < 0 || i >= points.rows() || done[i]) continue;
    const int j = map.partner[i];
    done[i] = 1;
    if (j < 0) continue;
    if (j == i) {
      points(i, map.axis) = map.plane;
      continue;
    }
    points.row(j) = reflect(points.row(i).transpose(), map.axis, map.plane).transpose();
    done[j] = 1;
  }
}

}  // namespace cd
