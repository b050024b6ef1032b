// Deforming relative to a drawing origin O (Deformer::deform with origin):
// (V_rest - O) + D formed in double and rounded once. For the cow moved to
// (2e4, -1.5e4, 3e4) with its cage, for every method: at rest the result is
// exactly float(V_rest - O); under a twist it is the double deformation minus
// O to float precision of the mesh's size, where world float positions are
// off by the float spacing at 3e4; with O = 0 it is the world float overload.
#include <gtest/gtest.h>

#include <cmath>

#include "core/deformer.hpp"
#include "core/lattice.hpp"
#include "test_util.hpp"

namespace {

using cd::Control;
using cd::MatrixX3d;
using cd::MatrixX3f;

TEST(RenderOrigin, RestIsExactlyFloatOfRestMinusOriginAndPosesKeepTheirPrecision) {
  const cd::Mesh& near_mesh = cd::test::test_mesh("cow");
  const Eigen::RowVector3d offset(2e4, -1.5e4, 3e4);
  cd::Mesh mesh = near_mesh;
  mesh.V = near_mesh.V.rowwise() + offset;
  const Eigen::RowVector3d lo = mesh.V.colwise().minCoeff(), hi = mesh.V.colwise().maxCoeff();
  const Eigen::RowVector3d O = 0.5 * (lo + hi);
  const double diag = (hi - lo).norm();
  Control cage = cd::test::enclosing_cage(near_mesh.V);
  cage.points = cage.points.rowwise() + offset;
  cd::BindOptions options;
  options.grid = 32;
  for (const cd::Deformer* d : cd::all_deformers()) {
    const std::string name(d->name());
    const Control rest = name == "ffd" ? cd::make_lattice(cd::fit_lattice(mesh.V, {4, 4, 4}, 0.05)) : cage;
    cd::Progress progress;
    const cd::Binding b = d->bind(mesh, rest, options, progress);

    // at rest: exactly float(V_rest - O), bit for bit
    MatrixX3f P;
    d->deform(b, rest, O, P);
    const MatrixX3f expected = (mesh.V.rowwise() - O).cast<float>();
    ASSERT_EQ(P.rows(), expected.rows()) << name;
    EXPECT_EQ((P - expected).cwiseAbs().maxCoeff(), 0.0f) << name;

    // a pose: each control point moved by a smooth field of ~5% of the size
    Control posed = rest;
    for (int i = 0; i < posed.points.rows(); ++i) {
      const Eigen::RowVector3d q = (rest.points.row(i) - O) / diag;
      posed.points.row(i) += 0.05 * diag * Eigen::RowVector3d(std::sin(3 * q.y()), std::cos(2 * q.z()), q.x() * q.y());
    }
    MatrixX3d Pd;
    d->deform(b, posed, Pd);  // double: V_rest + D
    MatrixX3f Pl, Pw, Pz;
    d->deform(b, posed, O, Pl);
    d->deform(b, posed, Pw);  // world float
    d->deform(b, posed, Eigen::RowVector3d::Zero(), Pz);
    const MatrixX3d ref = Pd.rowwise() - O;
    const double local_err = (Pl.cast<double>() - ref).cwiseAbs().maxCoeff();
    const double world_err = ((Pw.cast<double>().rowwise() - O) - ref).cwiseAbs().maxCoeff();
    EXPECT_GT((Pd - mesh.V).cwiseAbs().maxCoeff(), 1e-3 * diag) << name << ": the pose moved nothing";
    EXPECT_LE(local_err, 1e-6 * diag) << name;
    EXPECT_GT(world_err, 100 * local_err) << name << ": world float is not visibly worse, the test cannot tell";
    EXPECT_EQ((Pz - Pw).cwiseAbs().maxCoeff(), 0.0f) << name << ": O = 0 is the world overload";
    std::printf("%-16s relative to O %.3g, world float %.3g (of a diagonal %.3g)\n", name.c_str(), local_err,
                world_err, diag);
  }
}

}  // namespace
