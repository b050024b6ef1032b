// When the editor deforms the mesh again (src/editor/deform_step.hpp), driven
// as App's frame drives it: a key of the document's revision, the bind
// service's serial, the vector-field positions' serial and whether strokes
// may go on top. A pose edit, an undo and a redo each deform exactly once; a
// setter given the current value, a frame without changes and a drag starting
// deform nothing; a rebind deforms at the same revision; a vector-field drag
// step deforms. Positions are checked against the affine map the pose applies
// to the cage: mean value coordinates reproduce affine maps exactly, so the
// deformed mesh is that map of the rest mesh, computed here by hand.
#include "editor/deform_step.hpp"

#include "no_gl_guard.hpp"

#include <gtest/gtest.h>

#include <memory>

#include "core/cage.hpp"
#include "editor/bind_service.hpp"
#include "editor/document.hpp"
#include "editor/history.hpp"

namespace {

using cd::MatrixX3d;
using cd::MatrixX3f;
using cd::editor::BindService;
using cd::editor::DeformKey;
using cd::editor::DeformStep;
using cd::editor::Document;
using cd::editor::Which;

// A document with random points inside the box [-1, 1]^3 (no faces) and that
// box as its cage (2 cells a side), posed at rest.
Document boxed_document() {
  auto m = std::make_shared<cd::Mesh>();
  m->V = MatrixX3d::Random(40, 3) * 0.8;
  m->F = cd::MatrixX3i::Zero(0, 3);
  Document d;
  d.set_mesh(m, "points.obj");
  auto cage = std::make_shared<cd::Control>(
      cd::make_box_cage(Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(1, 1, 1), 2));
  d.set_control(Which::Cage, cage, cd::editor::cage_edges(*cage), "box");
  return d;
}

std::shared_ptr<const cd::Binding> mvc_binding(const Document& d) {
  const cd::Deformer* mvc = cd::find_deformer("mvc");
  if (!mvc) return nullptr;
  cd::Progress progress;
  return std::make_shared<cd::Binding>(mvc->bind(*d.mesh, *d.cage.rest, cd::BindOptions{}, progress));
}

// x -> A x + t on every row of P (#P by 3).
MatrixX3d affine(const MatrixX3d& P, const Eigen::Matrix3d& A, const Eigen::RowVector3d& t) {
  return (P * A.transpose()).rowwise() + t;
}

const Eigen::Matrix3d kA = (Eigen::Matrix3d() << 1.4, 0.2, 0.0, -0.1, 0.8, 0.3, 0.0, 0.1, 1.1).finished();
const Eigen::RowVector3d kT(0.3, -0.2, 0.5);

// What App's frame does with the deform: positions for the key of now,
// through the binding in use, relative to origin, when the step says so.
struct Viewer {
  DeformStep step;
  MatrixX3f P;
  Eigen::RowVector3d origin = Eigen::RowVector3d(0.25, -0.5, 1.0);
  std::uint64_t vf_serial = 0;
  bool layering = true;
  bool frame(const Document& d, const BindService& bind) {
    const DeformKey key{d.shape_serial(), bind.serial(), 0, vf_serial, layering};
    if (!step.due(key)) return false;
    step.computing(key);
    const cd::Binding& b = *bind.binding();
    cd::editor::deform_pose(*cd::find_deformer(b.method), b, d.cage, origin, P);
    return true;
  }
  // max |P - (Q - origin)| over all coordinates
  double error_to(const MatrixX3d& Q) const {
    return (P.cast<double>() - (Q.rowwise() - origin)).cwiseAbs().maxCoeff();
  }
};

class DeformStepTest : public ::testing::Test {
 protected:
  void SetUp() override {
    d = boxed_document();
    binding = mvc_binding(d);
    if (!binding) GTEST_SKIP() << "mvc is not in this build";
    bind.adopt(binding, Which::Cage, d.cage.version);
    ASSERT_TRUE(bind.fits(d.cage, Which::Cage, d.mesh->num_vertices()));
    ASSERT_TRUE(v.frame(d, bind));  // the first frame deforms
    ASSERT_FALSE(v.frame(d, bind));
  }
  Document d;
  std::shared_ptr<const cd::Binding> binding;
  BindService bind;
  Viewer v;
};

TEST_F(DeformStepTest, RestPoseGivesTheRestMesh) { EXPECT_LT(v.error_to(d.mesh->V), 1e-5); }

TEST_F(DeformStepTest, PoseEditDeformsOnceToTheAffineMap) {
  const std::uint64_t n = v.step.count();
  ASSERT_TRUE(d.pose_edit(Which::Cage, affine(d.cage.rest->points, kA, kT), "move").has_value());
  EXPECT_TRUE(v.frame(d, bind));
  EXPECT_FALSE(v.frame(d, bind));
  EXPECT_FALSE(v.frame(d, bind));
  EXPECT_EQ(v.step.count(), n + 1);
  EXPECT_LT(v.error_to(affine(d.mesh->V, kA, kT)), 1e-5);
}

TEST_F(DeformStepTest, SettersGivenTheCurrentValueDoNotDeform) {
  const std::uint64_t n = v.step.count();
  EXPECT_FALSE(d.set_pose(Which::Cage, d.cage.posed));
  EXPECT_FALSE(d.set_mode(d.mode));
  EXPECT_FALSE(d.set_grid(d.grid));
  EXPECT_FALSE(d.pose_edit(Which::Cage, d.cage.posed, "nothing").has_value());
  EXPECT_FALSE(v.frame(d, bind));
  EXPECT_EQ(v.step.count(), n);
}

TEST_F(DeformStepTest, KeysAndBindParametersChangeTheRevisionNotTheMesh) {
  // they reach the mesh through a pose (a frame of the track) or a new
  // binding, each of which deforms then
  const std::uint64_t n = v.step.count(), r = d.revision();
  cd::KeyframeTrack t;
  t.set_key(5, affine(d.cage.rest->points, kA, kT));
  d.set_track(t);
  EXPECT_TRUE(d.set_grid(d.grid + 8));
  EXPECT_TRUE(d.set_basis(1 - d.basis));
  EXPECT_TRUE(d.set_lattice_dims({5, 6, 7}));
  EXPECT_TRUE(d.set_lattice_padding(d.lattice_padding * 2));
  EXPECT_EQ(d.revision(), r + 5);
  EXPECT_FALSE(v.frame(d, bind));
  EXPECT_EQ(v.step.count(), n);
  ASSERT_TRUE(d.set_mode(cd::editor::Mode::Green));  // the method is what the mesh is computed from
  EXPECT_TRUE(v.frame(d, bind));
}

TEST_F(DeformStepTest, UndoAndRedoEachDeformOnceToThePoseTheyRestore) {
  cd::editor::History h;
  auto e = d.pose_edit(Which::Cage, affine(d.cage.rest->points, kA, kT), "move");
  ASSERT_TRUE(e.has_value());
  h.push(std::move(*e));
  ASSERT_TRUE(v.frame(d, bind));
  const std::uint64_t n = v.step.count();

  // undo (redo = false) or redo, then the frames after it
  auto step = [&](bool redo, const MatrixX3d& expected) {
    auto e = redo ? h.take_redo() : h.take_undo();
    ASSERT_TRUE(e.has_value());
    ASSERT_TRUE(d.apply(*e, redo));
    redo ? h.redone(std::move(*e)) : h.undone(std::move(*e));
    EXPECT_TRUE(v.frame(d, bind));
    EXPECT_FALSE(v.frame(d, bind));
    EXPECT_LT(v.error_to(expected), 1e-5);
  };
  step(false, d.mesh->V);
  step(true, affine(d.mesh->V, kA, kT));
  EXPECT_EQ(v.step.count(), n + 2);
}

TEST_F(DeformStepTest, RebindDeformsAtTheSameRevision) {
  // the pose is set, then the binding is replaced (a bind finishing, even
  // with a binding at the same address): the positions follow it
  ASSERT_TRUE(d.set_pose(Which::Cage, affine(d.cage.rest->points, kA, kT)));
  ASSERT_TRUE(v.frame(d, bind));
  const std::uint64_t r = d.revision(), n = v.step.count();
  bind.adopt(mvc_binding(d), Which::Cage, d.cage.version);
  EXPECT_EQ(d.revision(), r);
  EXPECT_TRUE(v.frame(d, bind));
  EXPECT_FALSE(v.frame(d, bind));
  bind.adopt(bind.binding(), Which::Cage, d.cage.version);
  EXPECT_TRUE(v.frame(d, bind));
  EXPECT_EQ(v.step.count(), n + 2);
  EXPECT_LT(v.error_to(affine(d.mesh->V, kA, kT)), 1e-5);
}

TEST_F(DeformStepTest, VectorFieldStepDeformsAtTheSameRevision) {
  const std::uint64_t r = d.revision(), n = v.step.count();
  ++v.vf_serial;  // a drag step moved the vector-field positions; the stroke is not in the document yet
  EXPECT_TRUE(v.frame(d, bind));
  EXPECT_FALSE(v.frame(d, bind));
  EXPECT_EQ(d.revision(), r);
  EXPECT_EQ(v.step.count(), n + 1);
}

TEST_F(DeformStepTest, StrokesGoBackOnTopWhenADragEndsNotWhenItStarts) {
  const std::uint64_t n = v.step.count();
  v.layering = false;  // a gizmo drag or playback begins: what is shown stays
  EXPECT_FALSE(v.frame(d, bind));
  ASSERT_TRUE(d.set_pose(Which::Cage, affine(d.cage.rest->points, kA, kT)));
  EXPECT_TRUE(v.frame(d, bind));  // the drag moves the cage
  EXPECT_FALSE(v.step.last().layering);
  v.layering = true;  // it ends: once more, with the strokes
  EXPECT_TRUE(v.frame(d, bind));
  EXPECT_FALSE(v.frame(d, bind));
  EXPECT_EQ(v.step.count(), n + 2);
  EXPECT_LT(v.error_to(affine(d.mesh->V, kA, kT)), 1e-5);
}

}  // namespace
