#include "core/rest_edit.hpp"

#include "core/autocage.hpp"
#include "core/errors.hpp"
#include "core/geometry.hpp"

namespace cd {

void move_rest_points(StackCage& cage, const std::vector<int>& idx, const MatrixX3d& positions) {
  if (positions.rows() != static_cast<Eigen::Index>(idx.size()))
    throw InvalidInput("moving " + std::to_string(idx.size()) + " rest points of " + cage.name + " needs " +
                       std::to_string(idx.size()) + " positions, not " + std::to_string(positions.rows()) + ".");
  const MatrixX3d edit = cage.own_edit();
  for (std::size_t k = 0; k < idx.size(); ++k) {
    if (idx[k] < 0 || idx[k] >= cage.rest.num_points())
      throw InvalidInput(cage.name + " has no point " + std::to_string(idx[k]) + "; it has " +
                         std::to_string(cage.rest.num_points()) + ".");
    cage.rest.points.row(idx[k]) = positions.row(Eigen::Index(k));
  }
  if (cage.posed.rows() > 0) cage.posed = cage.rest.points + edit;
}

void apply_pose_as_rest(StackCage& cage, const MatrixX3d& drawn) {
  if (drawn.rows() != cage.rest.num_points())
    throw InvalidInput("the pose of " + cage.name + " has " + std::to_string(drawn.rows()) +
                       " points but its rest has " + std::to_string(cage.rest.num_points()) + ".");
  cage.rest.points = drawn;
  cage.posed.resize(0, 3);
}

std::string RestFindings::summary() const {
  std::string s;
  if (outside_vertices > 0)
    s = std::to_string(outside_vertices) + (outside_vertices == 1 ? " mesh vertex lies" : " mesh vertices lie") +
        " outside the rest cage";
  if (self_intersecting) s += std::string(s.empty() ? "The rest cage" : ", and the cage") + " intersects itself";
  if (!s.empty()) s += "; move its points until the cage encloses the mesh without crossing itself.";
  return s;
}

RestFindings check_rest(const Control& cage, const MatrixX3d& V) {
  RestFindings r;
  if (cage.is_lattice() || cage.num_faces() == 0) return r;
  int outside = 0;
#pragma omp parallel for reduction(+ : outside) schedule(dynamic, 256)
  for (int i = 0; i < static_cast<int>(V.rows()); ++i)
    if (winding_number(cage.points, cage.faces, V.row(i).transpose()) < 0.5) ++outside;
  r.outside_vertices = outside;
  r.self_intersecting = cage_self_intersects(cage.points, cage.faces);
  return r;
}

void RestHistory::push(MatrixX3d rest, std::shared_ptr<const Binding> binding) {
  entries_.push_back({std::move(rest), std::move(binding)});
}

const RestHistory::Entry& RestHistory::undo() {
  entries_.pop_back();
  return entries_.back();
}

}  // namespace cd
