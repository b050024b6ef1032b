#include "core/methods/wachspress.hpp"

#include <omp.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>

#include "core/errors.hpp"
#include "core/geometry.hpp"
#include "core/weight_storage.hpp"
#include "core/memory_budget.hpp"

namespace cd {

namespace {

using V3 = Eigen::Vector3d;

constexpr double kCoplanar = 1e-9;  // times the diagonal: merge tolerance, and reflex-edge slack
constexpr double kOnFace = 1e-10;   // times the diagonal: a point this close to a face is on it

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }
  void unite(int a, int b) { parent[find(a)] = find(b); }
};

std::string one_based(int i) { return std::to_string(i + 1); }

}  // namespace

int ConvexPolytope::num_corners() const {
  return static_cast<int>(std::count(corner.begin(), corner.end(), char(1)));
}

ConvexPolytope convex_polytope(const MatrixX3d& CV, const MatrixX3i& CF) {
  const int nc = static_cast<int>(CV.rows()), nt = static_cast<int>(CF.rows());
  if (nc < 4 || nt < 4)
    throw InvalidInput("the cage needs at least 4 vertices and 4 triangles to enclose a volume.");
  if (CF.minCoeff() < 0 || CF.maxCoeff() >= nc)
    throw InvalidInput("the cage has a face index out of range.");
  const double diag = bounding_box(CV).diagonal();
  const double tol = kCoplanar * diag;

  std::vector<V3> tn(nt);
  for (int t = 0; t < nt; ++t) {
    const V3 a = CV.row(CF(t, 0)), b = CV.row(CF(t, 1)), c = CV.row(CF(t, 2));
    const V3 x = (b - a).cross(c - a);
    const double l = x.norm();
    if (!(l > 1e-14 * diag * diag))
      throw InvalidInput("cage triangle " + one_based(t) +
                         " is degenerate (no area); remove it or use --method mvc.");
    tn[t] = x / l;
  }

  // Edges (a < b) -> the triangles using them, and each triangle's vertex
  // opposite to an edge.
  std::map<std::pair<int, int>, std::vector<int>> edges;
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = CF(t, k), b = CF(t, (k + 1) % 3);
      edges[{std::min(a, b), std::max(a, b)}].push_back(t);
    }
  auto opposite = [&](int t, int a, int b) {
    for (int k = 0; k < 3; ++k)
      if (CF(t, k) != a && CF(t, k) != b) return CF(t, k);
    return CF(t, 0);
  };
  auto height = [&](int t, int v) {  // signed height of vertex v over triangle t's plane
    return tn[t].dot(V3(CV.row(v)) - V3(CV.row(CF(t, 0))));
  };

  UnionFind uf(nt);
  for (const auto& [e, ts] : edges) {
    if (ts.size() != 2)
      throw InvalidInput("the cage is not closed and 2-manifold (edge between vertices " +
                         one_based(e.first) + " and " + one_based(e.second) + " has " +
                         std::to_string(ts.size()) + " triangles); run `cagedeform check`.");
    const int s = ts[0], t = ts[1];
    const int os = opposite(s, e.first, e.second), ot = opposite(t, e.first, e.second);
    if (tn[s].dot(tn[t]) > 0.0 && std::abs(height(s, ot)) <= tol && std::abs(height(t, os)) <= tol)
      uf.unite(s, t);
  }

  ConvexPolytope P;
  P.triangle_face.assign(nt, -1);
  std::vector<int> root_face(nt, -1);
  int nf = 0;
  for (int t = 0; t < nt; ++t) {
    const int r = uf.find(t);
    if (root_face[r] < 0) root_face[r] = nf++;
    P.triangle_face[t] = root_face[r];
  }
  // Each face's plane: the area-weighted normal of its triangles, through
  // their mean vertex.
  P.normals.setZero(nf, 3);
  P.offsets.setZero(nf);
  std::vector<double> count(nf, 0.0);
  for (int t = 0; t < nt; ++t) {
    const V3 a = CV.row(CF(t, 0)), b = CV.row(CF(t, 1)), c = CV.row(CF(t, 2));
    P.normals.row(P.triangle_face[t]) += (b - a).cross(c - a).transpose();
  }
  for (int f = 0; f < nf; ++f) P.normals.row(f).normalize();
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) {
      const int f = P.triangle_face[t];
      P.offsets[f] += P.normals.row(f).dot(CV.row(CF(t, k)));
      count[f] += 1.0;
    }
  for (int f = 0; f < nf; ++f) P.offsets[f] /= count[f];

  // Convexity: across every edge between two faces, each triangle's far
  // vertex lies below the other's plane.
  std::vector<std::string> reflex;
  int num_reflex = 0;
  for (const auto& [e, ts] : edges) {
    const int s = ts[0], t = ts[1];
    if (P.triangle_face[s] == P.triangle_face[t]) continue;
    const int os = opposite(s, e.first, e.second), ot = opposite(t, e.first, e.second);
    if (height(s, ot) > tol || height(t, os) > tol) {
      if (++num_reflex <= 3)
        reflex.push_back("triangles " + one_based(s) + " and " + one_based(t) +
                         " at the edge between vertices " + one_based(e.first) + " and " +
                         one_based(e.second));
    }
  }
  if (num_reflex > 0) {
    std::string list;
    for (size_t i = 0; i < reflex.size(); ++i) list += (i ? "; " : "") + reflex[i];
    throw InvalidInput("the cage is not convex: " + std::to_string(num_reflex) + " edge" +
                       (num_reflex == 1 ? " bends" : "s bend") + " inward (" + list +
                       (num_reflex > 3 ? "; ..." : "") +
                       ", numbered from 1); Wachspress coordinates need a convex cage, use "
                       "--method mvc (mean value coordinates) instead.");
  }
  // A locally convex closed surface is convex; a self-overlapping one is not,
  // and shows as a vertex beyond some face's plane.
  for (int f = 0; f < nf; ++f)
    for (int v = 0; v < nc; ++v)
      if (P.normals.row(f).dot(CV.row(v)) - P.offsets[f] > 100.0 * tol)
        throw InvalidInput("the cage is not convex: vertex " + one_based(v) +
                           " lies beyond the plane of the face of triangle " +
                           one_based(static_cast<int>(std::find(P.triangle_face.begin(),
                                                                P.triangle_face.end(), f) -
                                                      P.triangle_face.begin())) +
                           "; Wachspress coordinates need a convex cage, use --method mvc "
                           "(mean value coordinates) instead.");

  // Corners: vertices where three or more faces meet.
  std::vector<std::vector<int>> vertex_faces(nc);
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) vertex_faces[CF(t, k)].push_back(P.triangle_face[t]);
  P.corner.assign(nc, 0);
  for (int v = 0; v < nc; ++v) {
    auto& fs = vertex_faces[v];
    std::sort(fs.begin(), fs.end());
    fs.erase(std::unique(fs.begin(), fs.end()), fs.end());
    P.corner[v] = fs.size() >= 3;
  }
  if (P.num_corners() < 4)
    throw InvalidInput("the cage has fewer than 4 corners; it does not enclose a volume.");

  // Each face's boundary: its triangles' edges whose other triangle lies in
  // another face, directed as in the triangles (counter-clockwise seen from
  // outside), chained into one loop; vertices on straight edges dropped.
  std::vector<std::map<int, int>> next(nf);
  for (const auto& [e, ts] : edges) {
    if (P.triangle_face[ts[0]] == P.triangle_face[ts[1]]) continue;
    for (int t : ts)
      for (int k = 0; k < 3; ++k) {
        const int a = CF(t, k), b = CF(t, (k + 1) % 3);
        if (std::min(a, b) == e.first && std::max(a, b) == e.second) next[P.triangle_face[t]][a] = b;
      }
  }
  P.loops.resize(nf);
  for (int f = 0; f < nf; ++f) {
    const auto& nx = next[f];
    if (nx.empty()) throw InvalidInput("the cage encloses no volume (one flat face).");
    const int start = nx.begin()->first;
    std::vector<int> loop;
    int v = start;
    do {
      loop.push_back(v);
      const auto it = nx.find(v);
      if (it == nx.end() || loop.size() > nx.size())
        throw InvalidInput("the face of cage triangle " +
                           one_based(static_cast<int>(std::find(P.triangle_face.begin(),
                                                                P.triangle_face.end(), f) -
                                                      P.triangle_face.begin())) +
                           " has a hole or touches itself; Wachspress coordinates need a convex "
                           "cage, use --method mvc instead.");
      v = it->second;
    } while (v != start);
    if (loop.size() != nx.size())
      throw InvalidInput("a flat region of the cage has more than one boundary; Wachspress "
                         "coordinates need a convex cage, use --method mvc instead.");
    for (int u : loop)
      if (P.corner[u]) P.loops[f].push_back(u);
  }
  return P;
}

namespace {

// Everything the per-point evaluation needs, computed once from the cage.
struct Prepared {
  ConvexPolytope poly;
  MatrixX3d CV;
  MatrixX3i CF;
  double eps = 0.0;  // kOnFace times the diagonal
  // Fan terms, grouped by vertex: weight of term_vertex[k] += D[k] / (h_a h_b h_c).
  std::vector<int> ta, tb, tc;
  std::vector<double> D;
  std::vector<int> vertex_begin;  // #C + 1: the terms of vertex v are [begin[v], begin[v+1])
  // Per face: twice the signed area of each corner's triangle (u_{j-1}, u_j,
  // u_{j+1}), the numerators of the 2-D coordinates.
  std::vector<std::vector<double>> corner_area;
  // #C by 3: the least-squares affine fit of the corners, x - p -> weights
  // (rows zero for vertices that are not corners; each column sums to 0).
  Eigen::Matrix<double, Eigen::Dynamic, 3> offset_map;
  std::vector<double> nx, ny, nz;  // the face normals, structure of arrays
  std::vector<double> off;         // the face planes' offsets relative to origin
  V3 origin = V3::Zero();          // the cage's box centre: distances keep their digits far away
};

Prepared prepare(const MatrixX3d& CV, const MatrixX3i& CF) {
  Prepared S;
  S.poly = convex_polytope(CV, CF);
  S.CV = CV;
  S.CF = CF;
  S.eps = kOnFace * bounding_box(CV).diagonal();
  const ConvexPolytope& P = S.poly;
  const int nc = static_cast<int>(CV.rows()), nt = static_cast<int>(CF.rows());
  S.origin = bounding_box(CV).center();
  for (int f = 0; f < P.num_faces(); ++f) {
    double o = 0.0;
    for (int v : P.loops[f]) o += P.normals.row(f).dot(CV.row(v) - S.origin.transpose());
    S.off.push_back(o / static_cast<double>(P.loops[f].size()));
    S.nx.push_back(P.normals(f, 0));
    S.ny.push_back(P.normals(f, 1));
    S.nz.push_back(P.normals(f, 2));
  }

  // Faces around each corner in order: in triangle (v, a, b) the next
  // triangle around v (counter-clockwise seen from outside) is the one
  // starting with edge (v, b).
  std::vector<std::vector<std::array<int, 3>>> around(nc);  // (triangle, a, b)
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) around[CF(t, k)].push_back({t, CF(t, (k + 1) % 3), CF(t, (k + 2) % 3)});
  S.vertex_begin.assign(nc + 1, 0);
  for (int v = 0; v < nc; ++v) {
    S.vertex_begin[v] = static_cast<int>(S.D.size());
    if (!P.corner[v]) continue;
    const auto& ring = around[v];
    std::vector<int> faces;
    int cur = 0;
    for (size_t step = 0; step < ring.size(); ++step) {
      const int f = P.triangle_face[ring[cur][0]];
      if (faces.empty() || faces.back() != f) faces.push_back(f);
      const int b = ring[cur][2];
      int nxt = -1;
      for (size_t i = 0; i < ring.size(); ++i)
        if (ring[i][1] == b) nxt = static_cast<int>(i);
      if (nxt < 0) throw InvalidInput("the cage is not 2-manifold at vertex " + one_based(v) + ".");
      cur = nxt;
    }
    while (faces.size() > 1 && faces.back() == faces.front()) faces.pop_back();
    const size_t first = S.D.size();
    double total = 0.0;
    for (size_t j = 1; j + 1 < faces.size(); ++j) {
      const V3 n1 = P.normals.row(faces[0]), nj = P.normals.row(faces[j]),
               nk = P.normals.row(faces[j + 1]);
      const double det = n1.dot(nj.cross(nk));
      S.ta.push_back(faces[0]);
      S.tb.push_back(faces[j]);
      S.tc.push_back(faces[j + 1]);
      S.D.push_back(det);
      total += det;
    }
    if (total < 0.0)
      for (size_t k = first; k < S.D.size(); ++k) S.D[k] = -S.D[k];
  }
  S.vertex_begin[nc] = static_cast<int>(S.D.size());

  S.corner_area.resize(P.num_faces());
  for (int f = 0; f < P.num_faces(); ++f) {
    const auto& L = P.loops[f];
    const int m = static_cast<int>(L.size());
    const V3 n = P.normals.row(f);
    for (int j = 0; j < m; ++j) {
      const V3 a = CV.row(L[(j + m - 1) % m]), b = CV.row(L[j]), c = CV.row(L[(j + 1) % m]);
      S.corner_area[f].push_back((b - a).cross(c - b).dot(n));
    }
  }

  // x - p = sum_v mu_v (c_v - mean) over the corners, mu = Cbar (Cbar^T Cbar)^-1 (x - p).
  std::vector<int> corners;
  for (int v = 0; v < nc; ++v)
    if (P.corner[v]) corners.push_back(v);
  V3 mean = V3::Zero();
  for (int v : corners) mean += CV.row(v).transpose();
  mean /= static_cast<double>(corners.size());
  Eigen::Matrix3d G = Eigen::Matrix3d::Zero();
  for (int v : corners) {
    const V3 d = CV.row(v).transpose() - mean;
    G += d * d.transpose();
  }
  const Eigen::Matrix3d Gi = G.inverse();
  S.offset_map.setZero(nc, 3);
  for (int v : corners) S.offset_map.row(v) = ((CV.row(v).transpose() - mean).transpose() * Gi);
  return S;
}

// 2-D Wachspress coordinates of p, a point of face f's plane inside it (up to
// eps), added into w: w_j = A_j / (a_{j-1} a_j) with A_j twice the area of
// corner j's triangle and a_j twice the area of (p, u_j, u_{j+1}); on an edge
// (distance to it at most eps) the linear coordinates along it.
void face_coordinates(const Prepared& S, int f, const V3& p, double* w) {
  const auto& L = S.poly.loops[f];
  const int m = static_cast<int>(L.size());
  const V3 n = S.poly.normals.row(f);
  double a[64];
  std::vector<double> big;
  double* area = a;
  if (m > 64) {
    big.resize(m);
    area = big.data();
  }
  int edge = -1;
  double edge_dist = S.eps;
  for (int j = 0; j < m; ++j) {
    const V3 u = S.CV.row(L[j]), v = S.CV.row(L[(j + 1) % m]);
    area[j] = (u - p).cross(v - p).dot(n);
    const double dist = area[j] / (v - u).norm();
    if (dist <= edge_dist) {
      edge_dist = dist;
      edge = j;
    }
  }
  if (edge >= 0) {
    const V3 u = S.CV.row(L[edge]), v = S.CV.row(L[(edge + 1) % m]);
    const double t = std::clamp((p - u).dot(v - u) / (v - u).squaredNorm(), 0.0, 1.0);
    w[L[edge]] += 1.0 - t;
    w[L[(edge + 1) % m]] += t;
    return;
  }
  double sum = 0.0;
  for (int j = 0; j < m; ++j) sum += S.corner_area[f][j] / (area[(j + m - 1) % m] * area[j]);
  for (int j = 0; j < m; ++j)
    w[L[j]] += S.corner_area[f][j] / (area[(j + m - 1) % m] * area[j]) / sum;
}

// Coordinates of one point x into w (#C); h and term are per-face and
// per-term scratch. Returns whether x is outside the cage.
bool wachspress_point(const Prepared& S, const V3& x, double* h, double* term, double* w) {
  const ConvexPolytope& P = S.poly;
  const int nc = static_cast<int>(S.CV.rows()), nf = P.num_faces();
  const double *nx = S.nx.data(), *ny = S.ny.data(), *nz = S.nz.data(), *off = S.off.data();
  const double x0 = x[0] - S.origin[0], x1 = x[1] - S.origin[1], x2 = x[2] - S.origin[2];
  double hmin = std::numeric_limits<double>::infinity();
#pragma omp simd reduction(min : hmin)
  for (int f = 0; f < nf; ++f) {
    const double hf = off[f] - (nx[f] * x0 + ny[f] * x1 + nz[f] * x2);
    h[f] = hf;
    hmin = hf < hmin ? hf : hmin;
  }
  if (hmin <= S.eps) {
    for (int v = 0; v < nc; ++v) w[v] = 0.0;
    if (hmin < -S.eps) {
      // Outside: the closest point p of the cage, its coordinates, and the
      // offset x - p through the corners' affine fit.
      const int t = closest_triangle(S.CV, S.CF, x);
      const V3 a = S.CV.row(S.CF(t, 0)), b = S.CV.row(S.CF(t, 1)), c = S.CV.row(S.CF(t, 2));
      const V3 bc = closest_point_barycentric(x, a, b, c);
      const V3 p = bc[0] * a + bc[1] * b + bc[2] * c;
      face_coordinates(S, P.triangle_face[t], p, w);
      const V3 d = x - p;
      for (int v = 0; v < nc; ++v) w[v] += S.offset_map.row(v).dot(d);
      return true;
    }
    // On a face (within eps): that face's 2-D coordinates at the projection.
    const int f = static_cast<int>(std::min_element(h, h + nf) - h);
    face_coordinates(S, f, x + hmin * V3(P.normals.row(f)), w);
    return false;
  }
#pragma omp simd
  for (int f = 0; f < nf; ++f) h[f] = 1.0 / h[f];
  const int nterm = static_cast<int>(S.D.size());
  const int *ta = S.ta.data(), *tb = S.tb.data(), *tc = S.tc.data();
  const double* D = S.D.data();
#pragma omp simd
  for (int k = 0; k < nterm; ++k) term[k] = D[k] * h[ta[k]] * h[tb[k]] * h[tc[k]];
  double sum = 0.0;
  const int* begin = S.vertex_begin.data();
  for (int v = 0; v < nc; ++v) {
    double s = 0.0;
    for (int k = begin[v]; k < begin[v + 1]; ++k) s += term[k];
    w[v] = s;
    sum += s;
  }
  const double inv = 1.0 / sum;
#pragma omp simd
  for (int v = 0; v < nc; ++v) w[v] *= inv;
  return false;
}

// Coordinates of every row of X, row i handed to write(i, w) by the thread
// that computes it; outside flags into outside.
template <class Write>
void wachspress_rows(const Prepared& S, const MatrixX3d& X, Progress& progress,
                     std::vector<char>* outside, Write&& write) {
  const int n = static_cast<int>(X.rows());
  const int nc = static_cast<int>(S.CV.rows());
  if (outside) outside->assign(n, 0);
  std::atomic<int> done{0};
  constexpr int kChunk = 256;
#pragma omp parallel
  {
    std::vector<double> h(S.poly.num_faces()), term(S.D.size() + 1), w(nc);
#pragma omp for schedule(dynamic, 1)
    for (int c0 = 0; c0 < n; c0 += kChunk) {
      if (progress.cancelled()) continue;
      const int c1 = std::min(n, c0 + kChunk);
      for (int i = c0; i < c1; ++i) {
        const bool out = wachspress_point(S, X.row(i).transpose(), h.data(), term.data(), w.data());
        if (outside) (*outside)[i] = out;
        write(i, w.data());
      }
      const int d = done.fetch_add(c1 - c0) + (c1 - c0);
      if (omp_get_thread_num() == 0) progress.set(static_cast<double>(d) / n);
    }
  }
  progress.check();
  progress.set(1.0);
}

}  // namespace

MatrixXdR wachspress_coordinates(const MatrixX3d& X, const MatrixX3d& CV, const MatrixX3i& CF,
                                 Progress& progress, std::vector<char>* outside) {
  const Prepared S = prepare(CV, CF);
  MatrixXdR W(X.rows(), CV.rows());
  const int nc = static_cast<int>(CV.rows());
  wachspress_rows(S, X, progress, outside,
                  [&](int i, const double* w) { std::copy(w, w + nc, W.row(i).data()); });
  return W;
}

namespace {

class WachspressDeformer final : public Deformer {
 public:
  std::string_view name() const override { return "wachspress"; }
  std::string_view label() const override { return "Wachspress (convex)"; }
  std::string_view outside_behaviour() const override {
    return "Wachspress coordinates are continued from the closest point of the cage, with the "
           "offset carried by the cage's best-fit affine map, so they follow it continuously and "
           "affine maps are still reproduced";
  }

 protected:
  Binding compute(const Mesh& mesh, const Control& rest, const BindOptions&,
                  Progress& progress) const override {
    if (rest.is_lattice() || rest.num_faces() == 0)
      throw InvalidInput("Wachspress coordinates need a closed convex triangle cage, not a "
                         "lattice; use --method ffd for lattices.");
    progress.set_stage("Wachspress coordinates");
    const Prepared S = prepare(rest.points, rest.faces);
    const int nc = rest.num_points();
    require_dense_weights(mesh.num_vertices(), nc, "Wachspress coordinates",
                          "use a coarser cage or a decimated mesh");
    Binding b;
    b.dense = take_weight_matrix(mesh.num_vertices(), nc);
    std::vector<char> outside;
    wachspress_rows(S, mesh.V, progress, &outside, [&](int i, const double* w) {
      float* r = b.dense.data() + static_cast<std::ptrdiff_t>(i) * nc;
      for (int j = 0; j < nc; ++j) r[j] = static_cast<float>(w[j]);
    });
    for (char o : outside) b.outside += o;
    b.stats.emplace_back("polytope_faces", S.poly.num_faces());
    b.stats.emplace_back("corners", S.poly.num_corners());
    b.stats.emplace_back("ignored_vertices", nc - S.poly.num_corners());
    return b;
  }
};

}  // namespace

std::unique_ptr<Deformer> make_wachspress_deformer() {
  return std::make_unique<WachspressDeformer>();
}

}  // namespace cd
