// Several cages (core/cage_stack): levels compose by displacement, local
// cages blend without a seam, vertices outside every local cage stay, and
// editing a rest cage rebinds to what a file of the edited cage binds to.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>

#include "core/cage_stack.hpp"
#include "core/lattice.hpp"
#include "core/rest_edit.hpp"
#include "core/session.hpp"
#include "core/io/atomic_file.hpp"
#include "test_util.hpp"

namespace cd {
namespace {

StackCage make_stack_cage(const std::string& name, const std::string& method, Control rest,
                          double falloff = 0.0) {
  StackCage c;
  c.name = name;
  c.method = find_deformer(method);
  c.rest = std::move(rest);
  c.falloff = falloff;
  return c;
}

double diagonal(const MatrixX3d& V) { return bounding_box(V).diagonal(); }

// The affine map x -> A x + t of the rows of P, written here.
MatrixX3d affine(const Eigen::Matrix3d& A, const Eigen::Vector3d& t, const MatrixX3d& P) {
  MatrixX3d Q(P.rows(), 3);
  for (int i = 0; i < P.rows(); ++i) Q.row(i) = (A * P.row(i).transpose() + t).transpose();
  return Q;
}

// A smooth nonlinear map of space: a sideways wave along x (a bend).
MatrixX3d bend(const MatrixX3d& P, const Box& box) {
  MatrixX3d Q = P;
  const double L = box.extent()[0];
  for (int i = 0; i < P.rows(); ++i) {
    const double u = (P(i, 0) - box.min[0]) / L;
    Q(i, 1) += 0.15 * L * std::sin(M_PI * u);
    Q(i, 2) += 0.08 * L * std::cos(1.5 * M_PI * u);
  }
  return Q;
}

// Unique mesh edges.
std::vector<std::pair<int, int>> edges_of(const MatrixX3i& F) {
  std::set<std::pair<int, int>> s;
  for (int f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      s.emplace(std::min(a, b), std::max(a, b));
    }
  return {s.begin(), s.end()};
}

bool in_box(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return (p.array() > lo.array()).all() && (p.array() < hi.array()).all();
}

TEST(CageStack, FineCageAtRestUnderAffineCoarseCageGivesTheCoarseResult) {
  const Mesh& mesh = test::test_mesh("armadillo");
  const double diag = diagonal(mesh.V);
  CageStack stack;
  stack.levels.push_back({make_stack_cage("coarse", "mvc", make_ellipsoid_cage(mesh.V, 10, 6, 0.25))});
  stack.levels.push_back({make_stack_cage("fine", "mvc", make_ellipsoid_cage(mesh.V, 16, 9, 0.05))});
  Progress progress;
  const StackBinding b = bind_stack(stack, mesh, progress);
  const test::Affine a = test::random_affine(7, diag);
  stack.levels[0][0].posed = a.apply(stack.levels[0][0].rest.points);
  MatrixX3d P;
  stack_deform(b, stack, P);
  // The coarse cage alone.
  const Deformer* mvc = find_deformer("mvc");
  const Binding coarse = mvc->bind(mesh, stack.levels[0][0].rest, {}, progress);
  Control coarse_posed = coarse.rest;
  coarse_posed.points = stack.levels[0][0].posed;
  MatrixX3d P0;
  mvc->deform(coarse, coarse_posed, P0);
  std::printf("[ stack ] armadillo, fine MVC cage at rest under an affine coarse MVC cage: |P - coarse alone| "
              "%.2e diag, |P - affine| %.2e diag\n",
              (P - P0).rowwise().norm().maxCoeff() / diag,
              (P - affine(a.A, a.t, mesh.V)).rowwise().norm().maxCoeff() / diag);
  EXPECT_LT((P - P0).rowwise().norm().maxCoeff(), 1e-6 * diag * 4);  // float weights, two levels
  // And both are the affine map, computed here.
  EXPECT_LT((P - affine(a.A, a.t, mesh.V)).rowwise().norm().maxCoeff(), 1e-5 * diag);
  // The fine cage as drawn is the coarse map of its rest points.
  const auto shown = displayed_points(b, stack);
  EXPECT_LT((shown[1][0] - affine(a.A, a.t, stack.levels[1][0].rest.points)).rowwise().norm().maxCoeff(),
            1e-5 * diag);
}

TEST(CageStack, FineCageEqualToTheCoarseCageReproducesANonlinearCoarsePose) {
  // A level whose cage is the coarse cage itself: MVC interpolates at the
  // cage's vertices, so the fine cage follows the coarse pose exactly and the
  // mesh equals the coarse cage's result for any coarse pose.
  const Mesh& mesh = test::test_mesh("cow");
  const double diag = diagonal(mesh.V);
  const Control cage = make_ellipsoid_cage(mesh.V, 12, 7, 0.1);
  CageStack stack;
  stack.levels.push_back({make_stack_cage("coarse", "mvc", cage)});
  stack.levels.push_back({make_stack_cage("fine", "mvc", cage)});
  Progress progress;
  const StackBinding b = bind_stack(stack, mesh, progress);
  MatrixX3d posed = cage.points;
  posed.row(3) += Eigen::RowVector3d(0.2, -0.1, 0.15) * diag;
  posed.row(40) += Eigen::RowVector3d(-0.1, 0.05, 0.1) * diag;
  stack.levels[0][0].posed = posed;
  MatrixX3d P;
  stack_deform(b, stack, P);
  const Deformer* mvc = find_deformer("mvc");
  const Binding alone = mvc->bind(mesh, cage, {}, progress);
  Control c = cage;
  c.points = posed;
  MatrixX3d P0;
  mvc->deform(alone, c, P0);
  EXPECT_LT((P - P0).rowwise().norm().maxCoeff(), 1e-6 * diag);
  EXPECT_GT((P - mesh.V).rowwise().norm().maxCoeff(), 1e-3 * diag);  // it did move
}

// Edit fine, then coarse, then fine again, each by an affine map of what is
// drawn: the mesh is the composed affine map (written here), with an FFD
// lattice at the coarse level and MVC at the fine one.
TEST(CageStack, AffineEditsAtEachLevelInAnyOrderComposeToAnAffineMap) {
  const Mesh& mesh = test::test_mesh("elephant");
  const double diag = diagonal(mesh.V);
  CageStack stack;
  stack.levels.push_back(
      {make_stack_cage("lattice", "ffd", make_lattice(fit_lattice(mesh.V, {3, 3, 3}, 0.6)))});
  stack.levels.push_back({make_stack_cage("fine", "mvc", make_ellipsoid_cage(mesh.V, 16, 9, 0.05))});
  Progress progress;
  const StackBinding b = bind_stack(stack, mesh, progress);
  StackCage& coarse = stack.levels[0][0];
  StackCage& fine = stack.levels[1][0];
  const test::Affine a1 = test::random_affine(11, diag), a2 = test::random_affine(12, diag),
                     a3 = test::random_affine(13, diag);
  // Fine: its drawn points (its rest) mapped by a1.
  fine.posed = a1.apply(fine.rest.points);
  // Coarse: its rest mapped by a2.
  coarse.posed = a2.apply(coarse.rest.points);
  // Fine again: what is drawn now, mapped by a3; the edit is the difference.
  const MatrixX3d drawn = displayed_points(b, stack)[1][0];
  fine.posed += a3.apply(drawn) - drawn;
  MatrixX3d P;
  stack_deform(b, stack, P);
  // Displacements add: x + (a1 x - x) + (a2 x - x) + (a3(d(x)) - d(x)), with
  // d(x) = x + (a1 x - x) + (a2 x - x), all affine in x.
  const MatrixX3d& V = mesh.V;
  const MatrixX3d d = a1.apply(V) + a2.apply(V) - V;
  const MatrixX3d expected = a3.apply(d);
  EXPECT_LT((P - expected).rowwise().norm().maxCoeff(), 2e-5 * diag);
}

TEST(CageStack, AnAffineMapGivenToEveryCageIsReproducedAndOutsideVerticesStay) {
  const Mesh& mesh = test::test_mesh("armadillo");
  const Box box = bounding_box(mesh.V);
  const double diag = box.diagonal();
  const Eigen::Vector3d pad = Eigen::Vector3d::Constant(0.02 * diag);
  const double mid = box.center()[0], w = 0.12 * box.extent()[0];
  // Two local box cages over the left and right parts, overlapping in the
  // middle, neither reaching the mesh's ends in x.
  Eigen::Vector3d loA = box.min - pad, hiA = box.max + pad, loB = loA, hiB = hiA;
  loA[0] = box.min[0] + 0.15 * box.extent()[0];
  hiA[0] = mid + w;
  loB[0] = mid - w;
  hiB[0] = box.max[0] - 0.15 * box.extent()[0];
  CageStack stack;
  stack.levels.push_back({make_stack_cage("left", "mvc", make_box_cage(loA, hiA, 3), 0.1),
                          make_stack_cage("right", "mvc", make_box_cage(loB, hiB, 3), 0.1)});
  Progress progress;
  const StackBinding b = bind_stack(stack, mesh, progress);
  const test::Affine a = test::random_affine(21, diag);
  for (StackCage& c : stack.levels[0]) c.posed = a.apply(c.rest.points);
  MatrixX3d P;
  stack_deform(b, stack, P);
  const MatrixX3d expected = affine(a.A, a.t, mesh.V);
  const MatrixXdR beta = blend_weights(stack.levels[0], mesh.V);
  int deep = 0, outside = 0;
  for (int i = 0; i < mesh.num_vertices(); ++i) {
    const Eigen::Vector3d p = mesh.V.row(i).transpose();
    if (!in_box(p, loA, hiA) && !in_box(p, loB, hiB)) {
      ++outside;
      EXPECT_EQ((P.row(i) - mesh.V.row(i)).norm(), 0.0) << i;  // exactly still
    } else if (beta.row(i).sum() >= 1.0) {
      ++deep;
      ASSERT_LT((P.row(i) - expected.row(i)).norm(), 1e-5 * diag) << i;
    }
  }
  EXPECT_GT(outside, 1000);
  EXPECT_GT(deep, mesh.num_vertices() / 3);

  // Under a global parent cage given the same map, every vertex follows it.
  CageStack two;
  two.levels.push_back({make_stack_cage("parent", "mvc", make_ellipsoid_cage(mesh.V, 12, 7, 0.1))});
  two.levels.push_back(stack.levels[0]);
  for (StackCage& c : two.levels[1]) c.posed.resize(0, 3);  // at rest on the parent
  two.levels[0][0].posed = a.apply(two.levels[0][0].rest.points);
  const StackBinding b2 = bind_stack(two, mesh, progress);
  stack_deform(b2, two, P);
  EXPECT_LT((P - expected).rowwise().norm().maxCoeff(), 1e-5 * diag);
}

// Edge stretch |e'| / |e| over the mesh's edges in the overlap of two
// local cages and inside one only, both cages posed by the same bend.
std::pair<double, double> overlap_and_single_stretch(double falloff_scale) {
  const Mesh& mesh = test::test_mesh("camel");
  const Box box = bounding_box(mesh.V);
  const double diag = box.diagonal();
  const double mid = box.center()[0], w = 0.1 * box.extent()[0];
  // Pad the outer faces more than the blend width, so every vertex outside
  // the overlap is deep inside one cage.
  const Eigen::Vector3d pad = Eigen::Vector3d::Constant(0.25 * diag);
  Eigen::Vector3d loA = box.min - pad, hiA = box.max + pad, loB = loA, hiB = hiA;
  hiA[0] = mid + w;
  loB[0] = mid - w;
  const double fA = falloff_scale * 2 * w / (hiA - loA).norm();
  const double fB = falloff_scale * 2 * w / (hiB - loB).norm();
  CageStack stack;
  stack.levels.push_back({make_stack_cage("front", "mvc", make_box_cage(loA, hiA, 2), fA),
                          make_stack_cage("back", "mvc", make_box_cage(loB, hiB, 2), fB)});
  Progress progress;
  const StackBinding b = bind_stack(stack, mesh, progress);
  for (StackCage& c : stack.levels[0]) c.posed = bend(c.rest.points, box);
  MatrixX3d P;
  stack_deform(b, stack, P);
  double overlap = 0, single = 0;
  for (const auto& [i, j] : edges_of(mesh.F)) {
    const Eigen::Vector3d p = mesh.V.row(i).transpose(), q = mesh.V.row(j).transpose();
    const double rest = (p - q).norm();
    if (rest <= 0) continue;
    const double s = (P.row(i) - P.row(j)).norm() / rest;
    const bool both_a = in_box(p, loA, hiA) && in_box(q, loA, hiA);
    const bool both_b = in_box(p, loB, hiB) && in_box(q, loB, hiB);
    const bool p_ab = in_box(p, loA, hiA) && in_box(p, loB, hiB);
    const bool q_ab = in_box(q, loA, hiA) && in_box(q, loB, hiB);
    if (p_ab || q_ab) overlap = std::max(overlap, s);
    else if (both_a != both_b) single = std::max(single, s);
  }
  return {overlap, single};
}

TEST(CageStack, OverlappingLocalCagesLeaveNoSeam) {
  const auto [overlap, single] = overlap_and_single_stretch(1.0);
  const auto [hard_overlap, hard_single] = overlap_and_single_stretch(1e-3);
  std::printf("[ stack ] camel, two bent local box cages: largest edge stretch %.3f in the overlap, %.3f inside "
              "one (blend 1e-3 as wide: %.3f vs %.3f)\n",
              overlap, single, hard_overlap, hard_single);
  EXPECT_GT(single, 1.0);
  EXPECT_LT(overlap, 1.5 * single) << "overlap " << overlap << " single " << single;
  // The same cages with a blend a thousand times narrower do tear: the
  // measure sees a seam when there is one.
  EXPECT_GT(hard_overlap, 1.5 * hard_single) << hard_overlap << " " << hard_single;
}

TEST(CageStack, BlendWeightsAreZeroOnTheBoundaryAndOneDeepInside) {
  const Control box = make_box_cage(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones(), 2);
  std::vector<StackCage> level{make_stack_cage("box", "mvc", box, 0.2 / std::sqrt(3.0))};  // width 0.2
  MatrixX3d Q(5, 3);
  Q << 0.5, 0.5, 0.5,   // deep: 0.5 from every face
      0.5, 0.5, 1e-9,   // on a face
      0.5, 0.5, 0.1,    // half the width in: s(1/2) = 1/2
      0.5, 0.5, 0.05,   // a quarter: s(1/4) = 0.103515625
      0.5, 0.5, -0.01;  // outside
  const MatrixXdR beta = blend_weights(level, Q);
  EXPECT_NEAR(beta(0, 0), 1.0, 1e-12);
  EXPECT_NEAR(beta(1, 0), 0.0, 1e-12);
  EXPECT_NEAR(beta(2, 0), 0.5, 1e-12);
  EXPECT_NEAR(beta(3, 0), 0.103515625, 1e-12);
  EXPECT_EQ(beta(4, 0), 0.0);
}

TEST(CageStack, BadStacksAreRefusedWithOneSentence) {
  const Mesh& mesh = test::test_mesh("bunny00");
  Progress progress;
  CageStack empty;
  EXPECT_THROW(bind_stack(empty, mesh, progress), InvalidInput);
  CageStack wrong;
  wrong.levels.push_back({make_stack_cage("c", "mvc", make_ellipsoid_cage(mesh.V))});
  wrong.levels[0][0].posed = MatrixX3d::Zero(3, 3);
  EXPECT_THROW(bind_stack(wrong, mesh, progress), InvalidInput);
  wrong.levels[0][0].posed.resize(0, 3);
  wrong.levels[0][0].method = find_deformer("ffd");
  EXPECT_THROW(bind_stack(wrong, mesh, progress), InvalidInput);
}

TEST(RestEdit, MovingARestPointAndRebindingEqualsBindingTheEditedCageFromAFile) {
  const Mesh& mesh = test::test_mesh("armadillo");
  const double diag = diagonal(mesh.V);
  StackCage cage = make_stack_cage("cage", "mvc", make_ellipsoid_cage(mesh.V, 16, 9, 0.05));
  const Deformer* mvc = cage.method;
  Progress progress;
  RestHistory history;
  const auto first = std::make_shared<const Binding>(mvc->bind(mesh, cage.rest, {}, progress));
  history.push(cage.rest.points, first);
  // A posed cage: the pose's own edit rides along with the rest.
  cage.posed = cage.rest.points;
  cage.posed.row(5) += Eigen::RowVector3d(0.01, 0.02, 0.0) * diag;
  const MatrixX3d edit_before = cage.own_edit();
  MatrixX3d moved(1, 3);
  moved.row(0) = cage.rest.points.row(20) * 1.04 + Eigen::RowVector3d(0.0, 0.01, 0.0) * diag;
  move_rest_points(cage, {20}, moved);
  EXPECT_EQ((cage.own_edit() - edit_before).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((cage.rest.points.row(20) - moved.row(0)).norm(), 0.0);
  const auto second = std::make_shared<const Binding>(mvc->bind(mesh, cage.rest, {}, progress));
  history.push(cage.rest.points, second);
  // The edited cage written to a file and bound from it.
  const std::string path = test::temp_dir("rest_edit") + "/edited.obj";
  write_points_obj(path, cage.rest.points, &cage.rest.faces);
  const Control from_file = load_cage(path);
  const Binding b_file = mvc->bind(mesh, from_file, {}, progress);
  const MatrixXdR W = second->weights(), Wf = b_file.weights();
  EXPECT_LT((W - Wf).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_GT((W - first->weights()).cwiseAbs().maxCoeff(), 1e-4);  // the edit changed them
  // Undo: the old rest shape and its binding, the same weights as at first.
  ASSERT_TRUE(history.can_undo());
  const RestHistory::Entry& back = history.undo();
  EXPECT_EQ(back.binding.get(), first.get());
  const Binding again = mvc->bind(mesh, make_stack_cage("c", "mvc", make_ellipsoid_cage(mesh.V, 16, 9, 0.05)).rest,
                                  {}, progress);
  EXPECT_EQ((back.binding->weights() - again.weights()).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_FALSE(history.can_undo());
}

TEST(RestEdit, ApplyPoseAsRestAndLiveFindings) {
  const Mesh& mesh = test::test_mesh("cow");
  StackCage cage = make_stack_cage("cage", "mvc", make_ellipsoid_cage(mesh.V, 12, 7, 0.05));
  EXPECT_EQ(check_rest(cage.rest, mesh.V).outside_vertices, 0);
  EXPECT_FALSE(check_rest(cage.rest, mesh.V).self_intersecting);
  EXPECT_TRUE(check_rest(cage.rest, mesh.V).summary().empty());
  // Shrinking the cage towards its centre leaves vertices outside (counted
  // here by the inside test of the scaled ellipsoid's own box: the cage at
  // 30% cannot hold the mesh's extreme vertices).
  const Eigen::RowVector3d centre = cage.rest.points.colwise().mean();
  cage.posed = (cage.rest.points.rowwise() - centre) * 0.3;
  cage.posed.rowwise() += centre;
  apply_pose_as_rest(cage, cage.posed);
  EXPECT_EQ(cage.posed.rows(), 0);
  const RestFindings f = check_rest(cage.rest, mesh.V);
  EXPECT_GT(f.outside_vertices, mesh.num_vertices() / 4);
  EXPECT_NE(f.summary().find("outside"), std::string::npos);
  // Pushing one vertex through the far side makes the cage cross itself.
  MatrixX3d through(1, 3);
  through.row(0) = centre + 2.0 * (centre - cage.rest.points.row(0));
  move_rest_points(cage, {0}, through);
  EXPECT_TRUE(check_rest(cage.rest, mesh.V).self_intersecting);
}

TEST(CageStackSession, LevelsLocalCagesAndEditedRestRoundTripAndReplay) {
  const Mesh& mesh = test::test_mesh("cow");
  const double diag = diagonal(mesh.V);
  const std::string dir = test::temp_dir("stack_session");
  const Control fine = make_ellipsoid_cage(mesh.V, 12, 7, 0.05), coarse = make_ellipsoid_cage(mesh.V, 8, 5, 0.3);
  const Box box = bounding_box(mesh.V);
  Eigen::Vector3d lo = box.min.array() - 0.02 * diag, hi = box.max.array() + 0.02 * diag;
  lo[0] = box.center()[0];
  const Control local = make_box_cage(lo, hi, 2);
  write_points_obj(dir + "/fine.obj", fine.points, &fine.faces);
  write_points_obj(dir + "/coarse.obj", coarse.points, &coarse.faces);
  write_polygons_obj(dir + "/local.obj", local.points, local.polygons);
  Session s;
  s.mesh_path = test::data_path("cow.off");
  s.control_path = dir + "/fine.obj";
  // an edited rest: the fine cage grown by 3%, posed by one vertex
  s.rest_edited = true;
  s.rest_points = fine.points * 1.03;
  s.posed_points = s.rest_points;
  s.posed_points.row(4) += Eigen::RowVector3d(0.0, 0.05, 0.0) * diag;
  SessionCage pc;
  pc.path = dir + "/coarse.obj";
  pc.posed_points = coarse.points;
  pc.posed_points.row(2) += Eigen::RowVector3d(0.04, 0.0, 0.03) * diag;
  s.levels.push_back({pc});
  SessionCage lc;
  lc.path = dir + "/local.obj";
  lc.falloff = 0.15;
  lc.posed_points = local.points;
  lc.posed_points.col(1).array() += 0.02 * diag;
  s.local_cages.push_back(lc);
  save_session(dir + "/s.json", s);
  const Session back = load_session(dir + "/s.json");
  ASSERT_EQ(back.levels.size(), 1u);
  ASSERT_EQ(back.local_cages.size(), 1u);
  EXPECT_TRUE(back.rest_edited);
  EXPECT_EQ(back.local_cages[0].falloff, 0.15);
  EXPECT_EQ((back.rest_points - s.rest_points).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((back.levels[0][0].posed_points - pc.posed_points).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(back.levels[0][0].path, pc.path);
  // The replay is the stack built here from the same cages.
  Progress progress;
  const ReplayResult r = replay_session(back, progress);
  CageStack stack;
  StackCage c = make_stack_cage("coarse", "mvc", load_cage(pc.path));
  c.posed = pc.posed_points;
  stack.levels.push_back({c});
  StackCage f = make_stack_cage("fine", "mvc", load_cage(s.control_path));
  f.rest.points = s.rest_points;
  f.posed = s.posed_points;
  StackCage l = make_stack_cage("local", "mvc", load_cage(lc.path), 0.15);
  l.posed = lc.posed_points;
  stack.levels.push_back({f, l});
  MatrixX3d P;
  stack_deform(bind_stack(stack, mesh, progress), stack, P);
  EXPECT_LT((r.P - P).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT((r.P - mesh.V).rowwise().norm().maxCoeff(), 1e-3 * diag);
  // A session of format 1 (one cage) still opens and has no stack.
  write_file_atomically(dir + "/v1.json", [&](std::ostream& o) {
    o << R"({"format": "cagedeform-session", "format_version": 1, "mesh": {"path": ")" << s.mesh_path
      << R"("}, "control": {"path": "fine.obj", "kind": "cage"}, "method": {"name": "mvc"}})";
  });
  const Session v1 = load_session(dir + "/v1.json");
  EXPECT_EQ(v1.loaded_version, 1);
  EXPECT_FALSE(v1.has_stack());
  // A level cage without a path is refused naming the field.
  write_file_atomically(dir + "/bad.json", [&](std::ostream& o) {
    o << R"({"format": "cagedeform-session", "format_version": 2, "mesh": {"path": "m.obj"},
            "control": {"path": "fine.obj"}, "levels": [[{"kind": "cage"}]]})";
  });
  try {
    load_session(dir + "/bad.json");
    ADD_FAILURE() << "a level cage without a path was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("levels[0][0].path"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cd
