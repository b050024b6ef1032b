#include "core/autocage.hpp"

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numbers>
#include <vector>

#include <Eigen/Geometry>

#include "core/autocage_voxels.hpp"
#include "core/errors.hpp"

namespace cd {
namespace {

using namespace autocage_detail;

// ------------------------------------------------------------------ decimation

struct DoubleTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};
using OMesh = OpenMesh::TriMesh_ArrayKernelT<DoubleTraits>;

void decimate(MatrixX3d& V, MatrixX3i& F, int target, Progress& progress,
              const std::function<void(double)>& report) {
  OMesh m;
  std::vector<OMesh::VertexHandle> vh(V.rows());
  for (int v = 0; v < V.rows(); ++v) vh[v] = m.add_vertex(OMesh::Point(V(v, 0), V(v, 1), V(v, 2)));
  for (int f = 0; f < F.rows(); ++f) {
    const auto fh = m.add_face(vh[F(f, 0)], vh[F(f, 1)], vh[F(f, 2)]);
    if (!fh.is_valid()) throw SolverError("the automatic cage's voxel surface is not manifold; try another --offset.");
  }
  m.request_vertex_status();
  m.request_edge_status();
  m.request_face_status();
  m.request_face_normals();
  m.update_face_normals();

  using Decimater = OpenMesh::Decimater::DecimaterT<OMesh>;
  Decimater dec(m);
  OpenMesh::Decimater::ModQuadricT<OMesh>::Handle quadric;
  OpenMesh::Decimater::ModNormalFlippingT<OMesh>::Handle flipping;
  dec.add(quadric);
  dec.add(flipping);
  dec.module(quadric).unset_max_err();
  dec.module(flipping).set_max_normal_deviation(60.0);
  dec.initialize();
  // One pass; an Observer reports progress and aborts on cancel (the
  // Cancelled exception is thrown after the pass, outside OpenMesh).
  struct CancelObserver : OpenMesh::Decimater::Observer {
    CancelObserver(Progress& p, const std::function<void(double)>& r, std::size_t n, int t)
        : Observer(500), progress(p), report(r), start(double(n)), target(t) {}
    void notify(size_t step) override {
      report(std::min(1.0, double(step) / std::max(1.0, start - target)));
    }
    bool abort() const override { return progress.cancelled(); }
    Progress& progress;
    const std::function<void(double)>& report;
    double start;
    int target;
  } observer(progress, report, m.n_vertices(), target);
  dec.set_observer(&observer);
  dec.decimate_to(std::size_t(target));
  dec.set_observer(nullptr);
  progress.check();
  m.garbage_collection();
  V.resize(Eigen::Index(m.n_vertices()), 3);
  for (auto v : m.vertices()) {
    const auto p = m.point(v);
    V.row(v.idx()) << p[0], p[1], p[2];
  }
  F.resize(Eigen::Index(m.n_faces()), 3);
  for (auto f : m.faces()) {
    int c = 0;
    for (auto v : m.fv_range(f)) F(f.idx(), c++) = v.idx();
  }
}

// ------------------------------------------------------------------ checks

double orient(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return (b - a).cross(c - a).dot(d - a);
}

// True when segment pq meets triangle abc (touching counts: conservative).
bool segment_meets_triangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b,
                            const Vec3& c) {
  const double op = orient(a, b, c, p), oq = orient(a, b, c, q);
  if ((op > 0 && oq > 0) || (op < 0 && oq < 0)) return false;
  if (op == 0 && oq == 0) return false;  // coplanar: left to the other edges
  const double s1 = orient(p, q, a, b), s2 = orient(p, q, b, c), s3 = orient(p, q, c, a);
  return (s1 >= 0 && s2 >= 0 && s3 >= 0) || (s1 <= 0 && s2 <= 0 && s3 <= 0);
}

bool triangles_meet(const Vec3 A[3], const Vec3 B[3]) {
  for (int e = 0; e < 3; ++e) {
    if (segment_meets_triangle(A[e], A[(e + 1) % 3], B[0], B[1], B[2])) return true;
    if (segment_meets_triangle(B[e], B[(e + 1) % 3], A[0], A[1], A[2])) return true;
  }
  return false;
}

struct Aabb {
  Vec3 lo, hi;
  bool overlaps(const Aabb& o) const {
    return (lo.array() <= o.hi.array()).all() && (o.lo.array() <= hi.array()).all();
  }
};

Aabb tri_box(const MatrixX3d& V, const MatrixX3i& F, int f) {
  Aabb b{V.row(F(f, 0)).transpose(), V.row(F(f, 0)).transpose()};
  for (int c = 1; c < 3; ++c) {
    b.lo = b.lo.cwiseMin(V.row(F(f, c)).transpose());
    b.hi = b.hi.cwiseMax(V.row(F(f, c)).transpose());
  }
  return b;
}

// Mesh triangles binned into a uniform grid by their boxes, for the queries
// of the push-out loop.
struct TriangleBins {
  Vec3 origin;
  double cell = 1;
  int n = 1;
  std::vector<std::vector<int>> bins;
  std::vector<Aabb> boxes;

  TriangleBins(const MatrixX3d& V, const MatrixX3i& F) : boxes(F.rows()) {
    const Vec3 lo = V.colwise().minCoeff(), hi = V.colwise().maxCoeff();
    n = std::clamp(int(std::cbrt(double(F.rows()) / 4.0)), 1, 64);
    cell = (hi - lo).maxCoeff() / n * (1 + 1e-9);
    origin = lo;
    bins.resize(std::size_t(n) * n * n);
    for (int f = 0; f < F.rows(); ++f) {
      boxes[f] = tri_box(V, F, f);
      int l[3], h[3];
      range(boxes[f], l, h);
      for (int k = l[2]; k <= h[2]; ++k)
        for (int j = l[1]; j <= h[1]; ++j)
          for (int i = l[0]; i <= h[0]; ++i) bins[i + n * (j + n * k)].push_back(f);
    }
  }
  void range(const Aabb& b, int* l, int* h) const {
    for (int d = 0; d < 3; ++d) {
      l[d] = std::clamp(int(std::floor((b.lo[d] - origin[d]) / cell)), 0, n - 1);
      h[d] = std::clamp(int(std::floor((b.hi[d] - origin[d]) / cell)), 0, n - 1);
    }
  }
  // Calls visit(f) for candidate triangles whose box overlaps b (may repeat
  // a triangle); stops when visit returns true; returns whether it did.
  template <class Visit>
  bool query(const Aabb& b, Visit&& visit) const {
    int l[3], h[3];
    range(b, l, h);
    for (int k = l[2]; k <= h[2]; ++k)
      for (int j = l[1]; j <= h[1]; ++j)
        for (int i = l[0]; i <= h[0]; ++i)
          for (int f : bins[i + n * (j + n * k)])
            if (b.overlaps(boxes[f]) && visit(f)) return true;
    return false;
  }
};

// Cage faces that meet some mesh triangle (flag per cage face); returns count.
int crossing_faces(const MatrixX3d& CV, const MatrixX3i& CF, const MatrixX3d& MV,
                   const MatrixX3i& MF, const TriangleBins& bins, std::vector<char>& flag) {
  flag.assign(CF.rows(), 0);
  int count = 0;
#pragma omp parallel for schedule(dynamic, 4) reduction(+ : count)
  for (int c = 0; c < int(CF.rows()); ++c) {
    const Aabb cb = tri_box(CV, CF, c);
    const Vec3 A[3] = {CV.row(CF(c, 0)), CV.row(CF(c, 1)), CV.row(CF(c, 2))};
    const bool hit = bins.query(cb, [&](int f) {
      const Vec3 B[3] = {MV.row(MF(f, 0)), MV.row(MF(f, 1)), MV.row(MF(f, 2))};
      return triangles_meet(A, B);
    });
    if (hit) {
      flag[c] = 1;
      ++count;
    }
  }
  return count;
}

// True when two cage faces that share no edge intersect (faces sharing one
// vertex: only their opposite edges are tested).
bool self_intersects(const MatrixX3d& V, const MatrixX3i& F) {
  const int n = int(F.rows());
  std::vector<Aabb> boxes(n);
  for (int f = 0; f < n; ++f) boxes[f] = tri_box(V, F, f);
  bool found = false;
#pragma omp parallel for schedule(dynamic, 8)
  for (int a = 0; a < n; ++a) {
    if (found) continue;
    for (int b = a + 1; b < n && !found; ++b) {
      if (!boxes[a].overlaps(boxes[b])) continue;
      int shared = 0, sa = -1, sb = -1;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          if (F(a, i) == F(b, j)) {
            ++shared;
            sa = i;
            sb = j;
          }
      if (shared >= 2) continue;
      const Vec3 A[3] = {V.row(F(a, 0)), V.row(F(a, 1)), V.row(F(a, 2))};
      const Vec3 B[3] = {V.row(F(b, 0)), V.row(F(b, 1)), V.row(F(b, 2))};
      bool hit;
      if (shared == 1) {
        hit = segment_meets_triangle(A[(sa + 1) % 3], A[(sa + 2) % 3], B[0], B[1], B[2]) ||
              segment_meets_triangle(B[(sb + 1) % 3], B[(sb + 2) % 3], A[0], A[1], A[2]);
      } else {
        hit = triangles_meet(A, B);
      }
      if (hit) {
#pragma omp atomic write
        found = true;
      }
    }
  }
  return found;
}

// Solid angle of triangle abc seen from p (Van Oosterom & Strackee 1983).
double solid_angle(const Vec3& a0, const Vec3& b0, const Vec3& c0, const Vec3& p) {
  const Vec3 a = a0 - p, b = b0 - p, c = c0 - p;
  const double la = a.norm(), lb = b.norm(), lc = c.norm();
  const double num = a.dot(b.cross(c));
  const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
  return 2.0 * std::atan2(num, den);
}

// Mesh vertices whose winding number with respect to the cage is below 1/2.
int outside_vertices(const MatrixX3d& CV, const MatrixX3i& CF, const MatrixX3d& MV) {
  int outside = 0;
#pragma omp parallel for schedule(static) reduction(+ : outside)
  for (int v = 0; v < int(MV.rows()); ++v) {
    const Vec3 p = MV.row(v);
    double w = 0;
    for (int f = 0; f < CF.rows(); ++f)
      w += solid_angle(CV.row(CF(f, 0)), CV.row(CF(f, 1)), CV.row(CF(f, 2)), p);
    if (w / (4.0 * std::numbers::pi) < 0.5) ++outside;
  }
  return outside;
}

double volume_of(const MatrixX3d& V, const MatrixX3i& F) {
  double v = 0;
  for (int f = 0; f < F.rows(); ++f)
    v += V.row(F(f, 0)).dot(V.row(F(f, 1)).cross(V.row(F(f, 2))));
  return v / 6.0;
}

MatrixX3d normals_of(const MatrixX3d& V, const MatrixX3i& F) {
  MatrixX3d N = MatrixX3d::Zero(V.rows(), 3);
  for (int f = 0; f < F.rows(); ++f) {
    const Vec3 a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const Vec3 n = (b - a).cross(c - a);
    for (int k = 0; k < 3; ++k) N.row(F(f, k)) += n.transpose();
  }
  for (int v = 0; v < V.rows(); ++v) {
    const double l = N.row(v).norm();
    if (l > 0) N.row(v) /= l;
  }
  return N;
}

// One run of the pipeline at offset r (in cells). Returns false (leaving a
// reason) when the result is not a valid enclosing cage.
bool attempt(const Mesh& mesh, const TriangleBins& mesh_boxes, int resolution, double r,
             int target, Progress& progress, double p0, double p1, MatrixX3d& V, MatrixX3i& F) {
  auto report = [&](double t) { progress.set(p0 + (p1 - p0) * t); };
  const Vec3 lo = mesh.V.colwise().minCoeff(), hi = mesh.V.colwise().maxCoeff();
  Grid g;
  g.h = (hi - lo).maxCoeff() / resolution;
  const int margin = int(std::ceil(r)) + 3;
  for (int d = 0; d < 3; ++d) g.n[d] = int(std::ceil((hi[d] - lo[d]) / g.h)) + 2 * margin;
  g.origin = lo - Vec3::Constant(margin * g.h);
  g.cells.assign(std::size_t(g.size()), 0);

  progress.set_stage("voxelising");
  for (int f = 0; f < mesh.F.rows(); ++f) {
    if (f % 4096 == 0) progress.check();
    mark_triangle(g, mesh.V.row(mesh.F(f, 0)), mesh.V.row(mesh.F(f, 1)),
                  mesh.V.row(mesh.F(f, 2)), 0);
  }
  fill_interior(g);
  report(0.1);
  progress.check();
  progress.set_stage("offsetting");
  dilate(g, r);
  // The repair can close off pockets of empty cells; filling them can create
  // new critical configurations: alternate until neither changes anything,
  // so the boundary is one outward shell per part, without inner shells.
  do {
    make_well_composed(g, progress);
  } while (fill_interior(g) > 0);
  report(0.2);
  progress.set_stage("extracting the boundary");
  extract_boundary(g, V, F);
  taubin_smooth(V, F, 10);
  report(0.3);
  progress.set_stage("decimating");
  decimate(V, F, target, progress, [&](double t) { report(0.3 + 0.4 * t); });
  report(0.7);

  progress.set_stage("pushing out");
  std::vector<char> flag;
  const double step = 0.25 * g.h;
  for (int it = 0; it < 60; ++it) {
    progress.check();
    if (crossing_faces(V, F, mesh.V, mesh.F, mesh_boxes, flag) == 0) break;
    const MatrixX3d N = normals_of(V, F);
    std::vector<char> move(V.rows(), 0);
    for (int f = 0; f < F.rows(); ++f)
      if (flag[f])
        for (int k = 0; k < 3; ++k) move[F(f, k)] = 1;
    for (int v = 0; v < V.rows(); ++v)
      if (move[v]) V.row(v) += step * N.row(v);
    if (it == 59) return false;
  }
  report(0.85);
  progress.set_stage("verifying");
  if (self_intersects(V, F)) return false;
  if (outside_vertices(V, F, mesh.V) > 0) return false;
  if (volume_of(V, F) <= 0) return false;
  report(1.0);
  return true;
}

}  // namespace

AutoCage make_auto_cage(const Mesh& mesh, const AutoCageOptions& options, Progress& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  if (mesh.V.rows() == 0 || mesh.F.rows() == 0)
    throw InvalidInput("the mesh " + mesh.path +
                       " has no triangles; an automatic cage needs a triangle mesh.");
  if (options.target_vertices < 8)
    throw InvalidInput("the target vertex count " + std::to_string(options.target_vertices) +
                       " is below 8; ask for at least 8 cage vertices.");
  if (!mesh.V.allFinite())
    throw InvalidInput("the mesh " + mesh.path + " has non-finite coordinates; fix the file.");
  const Vec3 lo = mesh.V.colwise().minCoeff(), hi = mesh.V.colwise().maxCoeff();
  const double longest = (hi - lo).maxCoeff();
  if (!(longest > 0))
    throw InvalidInput("the mesh " + mesh.path + " is flat or a single point; it cannot be caged.");

  const int resolution =
      options.resolution > 0
          ? std::clamp(options.resolution, 8, 512)
          : std::clamp(int(std::lround(6.8 * std::sqrt(double(options.target_vertices)))), 32, 160);
  const double h = longest / resolution;
  double r = options.offset > 0 ? std::max(options.offset / h, 0.75) : 1.5;

  const TriangleBins mesh_boxes(mesh.V, mesh.F);

  AutoCage out;
  out.resolution = resolution;
  const int attempts = std::max(1, options.max_attempts);
  double r_fail = -1.0;  // the largest offset that failed, for the bisection
  bool have = false;
  for (int a = 0; a < attempts; ++a) {
    MatrixX3d V;
    MatrixX3i F;
    const double p0 = double(a) / attempts, p1 = double(a + 1) / attempts;
    ++out.attempts;
    if (attempt(mesh, mesh_boxes, resolution, r, options.target_vertices, progress, p0, p1, V, F)) {
      out.V = std::move(V);
      out.F = std::move(F);
      out.offset = r * h;
      have = true;
      // Bisection: one try halfway between the failing and the passing offset.
      if (r_fail < 0 || r - r_fail < 0.25 || a + 1 == attempts) break;
      r = 0.5 * (r + r_fail);
      r_fail = -1.0;  // stop after the midpoint, pass or fail
      continue;
    }
    if (have) break;  // the midpoint failed: keep the passing cage
    r_fail = r;
    r *= 1.5;
  }
  if (have) {
    out.mesh_volume = std::abs(volume_of(mesh.V, mesh.F));
    out.cage_volume = volume_of(out.V, out.F);
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    progress.set(1.0);
    return out;
  }
  throw SolverError("no valid cage was found for " + mesh.path + " after " +
                    std::to_string(attempts) +
                    " offsets; try a larger --offset or more --target-vertices.");
}

bool cage_self_intersects(const MatrixX3d& V, const MatrixX3i& F) { return self_intersects(V, F); }

}  // namespace cd
