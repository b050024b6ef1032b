#pragma once
// Soft selection (falloff around the selected control points) and symmetric
// editing (mirror pairs across an axis-aligned plane) for cages and lattices.
//
// Usage (editor gizmo drag):
//   // on drag start:
//   MatrixX3d start = posed.points;
//   Eigen::VectorXd w = cd::soft_selection_weights(start, selected, radius,
//                                                  cd::Falloff::Smooth);
//   // every frame (delta: the gizmo's transform since drag start, world space):
//   cd::apply_weighted_transform(posed.points, start, w, delta);
//   // with symmetry on (pairs found once when the control is loaded or the
//   // axis changes; tell the user about map.unpaired):
//   cd::MirrorMap map = cd::shape_mirror_pairs(rest.points, 0);
//   std::vector<int> moved = indices with w > 0;  // the points the drag changed
//   cd::mirror_edit(posed.points, map, moved);
// The viewport shows w per point (e.g. colour) and the radius as a sphere.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace cd {

enum class Falloff {
  Smooth,  // (1 - (d/r)^2)^2: C1 at d = r, flat at d = 0
  Cosine,  // (1 + cos(pi d / r)) / 2
  Linear,  // 1 - d/r
};
std::string falloff_name(Falloff f);
Falloff parse_falloff(const std::string& name);  // throws InvalidInput

// The falloff profile at distance d for radius r: 1 at d = 0, 0 for d >= r,
// decreasing in between. r <= 0 gives 1 at d = 0 and 0 elsewhere.
double falloff_weight(double d, double r, Falloff f);

// Weight per point (#P): 1 for the selected points (indices into points, #P by
// 3), falloff_weight(d, radius) for the others, with d the Euclidean distance
// to the nearest selected point. radius 0: a hard selection. Throws
// InvalidInput for an index out of range or a negative radius. O(#P * #sel).
Eigen::VectorXd soft_selection_weights(const MatrixX3d& points, const std::vector<int>& selected,
                                       double radius, Falloff falloff = Falloff::Smooth);

// points = start + w .* (delta(start) - start) row by row: each point moves by
// its weight's share of the displacement the full transform would give it.
// start and points are #P by 3, w is #P.
void apply_weighted_transform(MatrixX3d& points, const MatrixX3d& start, const Eigen::VectorXd& w,
                              const Eigen::Affine3d& delta);

// Mirror partners across the plane x_axis = plane (axis 0, 1, 2 for X, Y, Z).
struct MirrorMap {
  int axis = 0;
  double plane = 0.0;
  double tolerance = 0.0;
  std::vector<int> partner;   // #P: the mirror of i, i itself on the plane, -1 without partner
  std::vector<int> unpaired;  // the points without partner, ascending
  int on_plane = 0;           // points within tolerance of the plane
  bool complete() const { return unpaired.empty(); }
  // "12 of 200 points have no mirror partner across X (tolerance 0.001): 3, 17, ..."
  std::string report() const;
};

// The mid-plane of the points' bounding box along axis (a symmetric cage's
// plane of symmetry when it is not at the origin).
double mirror_plane_center(const MatrixX3d& points, int axis);

// Pairs every point with the point nearest to its reflection, when that point
// is within tolerance and the relation is mutual; points within tolerance of
// the plane map to themselves. Spatial hashing: about O(#P). Throws
// InvalidInput for an axis outside 0..2 or a non-positive tolerance.
MirrorMap find_mirror_pairs(const MatrixX3d& points, int axis, double plane, double tolerance);

// The mirror pairs the editor uses: points across their own bounding box's
// mid-plane along axis (mirror_plane_center), with a tolerance of 1e-4 of the
// box's diagonal, so the same shape pairs alike in any unit and at any
// distance from the origin. Throws InvalidInput for an axis outside 0..2.
MirrorMap shape_mirror_pairs(const MatrixX3d& points, int axis);

// Makes an edit symmetric: for each index in edited, its partner gets the
// reflection of its position; an on-plane point is projected back onto the
// plane. When both points of a pair were edited, the first listed wins.
// Points without partner are left as edited.
void mirror_edit(MatrixX3d& points, const MirrorMap& map, const std::vector<int>& edited);

// The reflection of p across the map's plane.
Eigen::Vector3d reflect(const Eigen::Vector3d& p, int axis, double plane);

}  // namespace cd
