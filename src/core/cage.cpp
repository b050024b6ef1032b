#include "core/cage.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <atomic>
#include <map>
#include <numeric>

#include "core/errors.hpp"
#include "core/geometry.hpp"
#include "core/io/mesh_io.hpp"

namespace cd {

namespace {

std::string edge_name(int a, int b) {
  std::string s = "(";
  s += std::to_string(a + 1);
  s += ',';
  s += std::to_string(b + 1);
  s += ')';
  return s;
}

std::string first_few(const std::vector<std::string>& items) {
  std::string s;
  for (size_t i = 0; i < items.size() && i < 5; ++i) s += (i ? " " : "") + items[i];
  if (items.size() > 5) s += " ...";
  return s;
}

int find_root(std::vector<int>& parent, int x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

}  // namespace

CageReport check_cage(const MatrixX3d& V, const MatrixX3i& F, const std::string& name,
                      const Mesh* mesh) {
  CageReport r;
  const int nv = static_cast<int>(V.rows());
  const int nf = static_cast<int>(F.rows());
  if (nf == 0) {
    r.errors.push_back(name + ": the cage has no faces; a cage is a closed triangle mesh.");
    return r;
  }
  const double diag = nv > 0 ? bounding_box(V).diagonal() : 0.0;

  // Undirected edges -> the directed half-edges of the faces using them.
  std::map<std::pair<int, int>, std::vector<std::pair<int, bool>>> edges;  // face, forward?
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      edges[{std::min(a, b), std::max(a, b)}].push_back({f, a < b});
    }
  std::vector<std::string> boundary, nonmanifold, inconsistent;
  for (const auto& [e, uses] : edges) {
    if (uses.size() == 1) boundary.push_back(edge_name(e.first, e.second));
    else if (uses.size() > 2) nonmanifold.push_back(edge_name(e.first, e.second));
    else if (uses[0].second == uses[1].second) inconsistent.push_back(edge_name(e.first, e.second));
  }
  r.boundary_edges = static_cast<int>(boundary.size());
  r.non_manifold_edges = static_cast<int>(nonmanifold.size());
  r.inconsistent_edges = static_cast<int>(inconsistent.size());
  if (!boundary.empty())
    r.errors.push_back(name + ": the cage has " + std::to_string(boundary.size()) +
                       " boundary edges (holes), e.g. " + first_few(boundary) +
                       "; close the holes so the cage is watertight.");
  if (!nonmanifold.empty())
    r.errors.push_back(name + ": " + std::to_string(nonmanifold.size()) +
                       " edges are shared by more than two faces (non-manifold), e.g. " +
                       first_few(nonmanifold) + "; remove the extra faces.");
  if (!inconsistent.empty())
    r.errors.push_back(name + ": " + std::to_string(inconsistent.size()) +
                       " edges join faces of opposite orientation, e.g. " +
                       first_few(inconsistent) + "; make the face winding consistent.");

  // Non-manifold vertices: the faces around a vertex must form one fan
  // (connected through shared edges). Union-find over corners.
  {
    std::vector<std::vector<int>> vf(nv);
    for (int f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k)
        if (F(f, k) >= 0 && F(f, k) < nv) vf[F(f, k)].push_back(f);
    std::vector<std::string> bad;
    for (int v = 0; v < nv; ++v) {
      const auto& fs = vf[v];
      if (fs.size() < 2) continue;
      std::vector<int> parent(fs.size());
      std::iota(parent.begin(), parent.end(), 0);
      // Two faces around v are adjacent when they share another vertex: sort
      // the (other vertex, face) pairs and join the faces of equal vertices,
      // O(k log k) in the valence k.
      std::vector<std::pair<int, int>> others;
      others.reserve(2 * fs.size());
      for (size_t i = 0; i < fs.size(); ++i)
        for (int a = 0; a < 3; ++a)
          if (F(fs[i], a) != v) others.emplace_back(F(fs[i], a), static_cast<int>(i));
      std::sort(others.begin(), others.end());
      for (size_t q = 1; q < others.size(); ++q)
        if (others[q].first == others[q - 1].first)
          parent[find_root(parent, others[q].second)] = find_root(parent, others[q - 1].second);
      int fans = 0;
      for (size_t i = 0; i < fs.size(); ++i) fans += find_root(parent, static_cast<int>(i)) == static_cast<int>(i);
      if (fans > 1) bad.push_back(std::to_string(v + 1));
    }
    r.non_manifold_vertices = static_cast<int>(bad.size());
    if (!bad.empty())
      r.errors.push_back(name + ": " + std::to_string(bad.size()) +
                         " vertices join separate fans of faces (non-manifold vertices), e.g. " +
                         first_few(bad) + "; split or weld them so each vertex has one fan.");
  }

  // Degenerate triangles: repeated indices or (near) zero area.
  {
    std::vector<std::string> bad;
    const double tiny = 1e-14 * diag * diag;
    for (int f = 0; f < nf; ++f) {
      const int a = F(f, 0), b = F(f, 1), c = F(f, 2);
      bool degenerate = a == b || b == c || a == c;
      if (!degenerate) {
        const Eigen::Vector3d pa = V.row(a), pb = V.row(b), pc = V.row(c);
        degenerate = 0.5 * (pb - pa).cross(pc - pa).norm() <= tiny;
      }
      if (degenerate) bad.push_back(std::to_string(f + 1));
    }
    r.degenerate_triangles = static_cast<int>(bad.size());
    if (!bad.empty())
      r.errors.push_back(name + ": " + std::to_string(bad.size()) +
                         " degenerate triangles (zero area), e.g. faces " + first_few(bad) +
                         "; remove them or move their vertices apart.");
  }

  // Duplicate and unused vertices (warnings).
  {
    std::vector<char> used(nv, 0);
    for (int f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k) used[F(f, k)] = 1;
    r.unused_vertices = static_cast<int>(std::count(used.begin(), used.end(), 0));
    if (r.unused_vertices > 0)
      r.warnings.push_back(name + ": " + std::to_string(r.unused_vertices) +
                           " vertices are used by no face; they get no weight and do not move the mesh.");
    // A vertex duplicates an earlier one within `cell` of it in the same grid
    // cell (the first of a cluster is not itself a duplicate): sort by cell (coordinates clamped into int64 range, so far-away
    // cages need no overflowing arithmetic) and compare within runs.
    const double cell = std::max(1e-9 * diag, 1e-300);
    auto cell_of = [&](double c) {
      return static_cast<long long>(std::clamp(std::floor(c / cell), -9.2e18, 9.2e18));
    };
    std::vector<std::pair<std::array<long long, 3>, int>> order(nv);
    for (int v = 0; v < nv; ++v)
      order[v] = {{cell_of(V(v, 0)), cell_of(V(v, 1)), cell_of(V(v, 2))}, v};
    std::sort(order.begin(), order.end());
    std::vector<int> dup_ids;
    for (size_t b = 0; b < order.size();) {
      size_t e = b + 1;
      while (e < order.size() && order[e].first == order[b].first) ++e;
      // Compare with the run's earlier non-duplicates only: they are more
      // than `cell` apart inside one cell, so there are a handful of them.
      std::vector<int> firsts;
      for (size_t i = b; i < e; ++i) {
        const int v = order[i].second;
        bool dup = false;
        for (int u : firsts) dup = dup || (V.row(v) - V.row(u)).norm() <= cell;
        if (dup) dup_ids.push_back(v);
        else firsts.push_back(v);
      }
      b = e;
    }
    std::sort(dup_ids.begin(), dup_ids.end());
    std::vector<std::string> dups;
    for (int v : dup_ids) dups.push_back(std::to_string(v + 1));
    r.duplicate_vertices = static_cast<int>(dups.size());
    if (!dups.empty())
      r.warnings.push_back(name + ": " + std::to_string(dups.size()) +
                           " vertices sit at the same position as another, e.g. " +
                           first_few(dups) + "; weld them unless the cage needs them.");
  }

  // Orientation: a closed consistent cage must enclose positive volume.
  if (r.boundary_edges == 0 && r.non_manifold_edges == 0 && r.inconsistent_edges == 0) {
    const double vol = signed_volume(V, F);
    if (vol < 0) {
      r.inward = true;
      r.warnings.push_back(name + ": the cage's faces point inward; they were flipped to point outward.");
    }
  }

  if (mesh && r.ok()) {
    MatrixX3i Fo = F;
    if (r.inward) Fo.col(1).swap(Fo.col(2));
    std::atomic<int> outside{0};
#pragma omp parallel for schedule(dynamic, 256)
    for (int i = 0; i < mesh->num_vertices(); ++i)
      if (winding_number(V, Fo, mesh->V.row(i).transpose()) < 0.5) ++outside;
    r.outside_vertices = outside;
    if (r.outside_vertices > 0)
      r.warnings.push_back(name + ": " + std::to_string(r.outside_vertices) + " of " +
                           std::to_string(mesh->num_vertices()) +
                           " mesh vertices lie outside the cage; they are extrapolated. "
                           "Enlarge the cage to enclose the whole mesh.");
  }
  return r;
}

MatrixX4i cage_polygons(const Control& c) {
  if (c.polygons.rows() > 0) return c.polygons;
  MatrixX4i P(c.faces.rows(), 4);
  for (int t = 0; t < c.faces.rows(); ++t) P.row(t) << c.faces(t, 0), c.faces(t, 1), c.faces(t, 2), -1;
  return P;
}

MatrixX3i triangulate_polygons(const MatrixX4i& polygons) {
  const long n = polygons.rows() + (polygons.col(3).array() >= 0).count();
  MatrixX3i F(n, 3);
  long t = 0;
  for (int p = 0; p < polygons.rows(); ++p) {
    F.row(t++) << polygons(p, 0), polygons(p, 1), polygons(p, 2);
    if (polygons(p, 3) >= 0) F.row(t++) << polygons(p, 0), polygons(p, 2), polygons(p, 3);
  }
  return F;
}

void check_polygons(const MatrixX3d& V, const MatrixX4i& polygons, const std::string& name,
                    CageReport& r) {
  r.quads = 0;
  r.max_nonplanarity = 0.0;
  int bent = 0;
  std::vector<std::string> examples;
  for (int p = 0; p < polygons.rows(); ++p) {
    if (polygons(p, 3) < 0) continue;
    ++r.quads;
    bool valid = true;
    for (int k = 0; k < 4; ++k) valid = valid && polygons(p, k) >= 0 && polygons(p, k) < V.rows();
    if (!valid) continue;
    Eigen::Matrix<double, 4, 3> Q;
    for (int k = 0; k < 4; ++k) Q.row(k) = V.row(polygons(p, k));
    const Eigen::RowVector3d c = Q.colwise().mean();
    const Eigen::Matrix<double, 4, 3> D = Q.rowwise() - c;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(D.transpose() * D);
    const Eigen::Vector3d normal = eig.eigenvectors().col(0);  // smallest eigenvalue: the plane's normal
    const double size = 0.5 * ((Q.row(2) - Q.row(0)).norm() + (Q.row(3) - Q.row(1)).norm());
    if (!(size > 0)) continue;
    const double off = (D * normal).cwiseAbs().maxCoeff() / size;
    r.max_nonplanarity = std::max(r.max_nonplanarity, off);
    if (off > 0.01) {
      ++bent;
      if (examples.size() < 5) examples.push_back(std::to_string(p + 1));
    }
  }
  if (r.split_polygons > 0)
    r.warnings.push_back(name + ": " + std::to_string(r.split_polygons) +
                         " faces have more than four sides and were fan-triangulated; split them "
                         "into quads and triangles for a predictable result.");
  if (bent > 0)
    r.warnings.push_back(name + ": " + std::to_string(bent) + " of " + std::to_string(r.quads) +
                         " quads are not planar (a corner up to " +
                         std::to_string(static_cast<int>(std::lround(100 * r.max_nonplanarity))) +
                         "% of the quad's size off its plane), e.g. faces " + first_few(examples) +
                         "; quad methods are bilinear on them, triangle methods split them along a "
                         "diagonal.");
}

std::vector<std::pair<int, int>> polygon_edges(const Control& c) {
  std::vector<std::pair<int, int>> e;
  const MatrixX4i P = cage_polygons(c);
  for (int p = 0; p < P.rows(); ++p) {
    const int n = P(p, 3) >= 0 ? 4 : 3;
    for (int k = 0; k < n; ++k) {
      int a = P(p, k), b = P(p, (k + 1) % n);
      if (a > b) std::swap(a, b);
      e.emplace_back(a, b);
    }
  }
  std::sort(e.begin(), e.end());
  e.erase(std::unique(e.begin(), e.end()), e.end());
  return e;
}

MatrixX4i mesh_polygons(const Mesh& m, int* split) {
  const SourceLayout& L = m.layout;
  std::vector<Eigen::Vector4i> polys;
  int n_split = 0;
  for (int p = 0; p < L.num_polygons(); ++p) {
    const int b = L.face_offsets[p], e = L.face_offsets[p + 1];
    if (e - b == 3 || e - b == 4) {
      polys.emplace_back(L.corners[b].v, L.corners[b + 1].v, L.corners[b + 2].v, e - b == 4 ? L.corners[b + 3].v : -1);
    } else if (e - b > 4) {
      ++n_split;
      for (int k = b + 1; k + 1 < e; ++k) polys.emplace_back(L.corners[b].v, L.corners[k].v, L.corners[k + 1].v, -1);
    }
  }
  MatrixX4i P(static_cast<long>(polys.size()), 4);
  for (size_t p = 0; p < polys.size(); ++p) P.row(static_cast<long>(p)) = polys[p].transpose();
  const MatrixX3i T = triangulate_polygons(P);
  // A mesh made in code (no layout, or one that does not match F): its triangles.
  // (Eigen's == needs equal sizes.)
  if (T.rows() != m.F.rows() || T != m.F) {
    P.resize(m.F.rows(), 4);
    for (int t = 0; t < m.F.rows(); ++t) P.row(t) << m.F(t, 0), m.F(t, 1), m.F(t, 2), -1;
    n_split = 0;
  }
  if (split) *split = n_split;
  return P;
}

Control make_cage(const Mesh& cage_mesh, std::vector<std::string>* warnings, const Mesh* mesh) {
  const std::string name = cage_mesh.path.empty() ? std::string("cage") : cage_mesh.path;
  int split = 0;
  Control c;
  c.points = cage_mesh.V;
  c.polygons = mesh_polygons(cage_mesh, &split);
  c.faces = cage_mesh.F;
  CageReport r = check_cage(cage_mesh.V, c.faces, name, mesh);
  if (!r.ok()) throw InvalidInput(r.errors.front());
  r.split_polygons = split;
  check_polygons(c.points, cage_polygons(c), name, r);
  if (r.inward) {
    c.faces.col(1).swap(c.faces.col(2));
    for (int p = 0; p < c.polygons.rows(); ++p) {
      if (c.polygons(p, 3) >= 0) std::swap(c.polygons(p, 1), c.polygons(p, 3));  // (a,b,c,d) -> (a,d,c,b)
      else std::swap(c.polygons(p, 1), c.polygons(p, 2));
    }
    if (c.num_quads() > 0) c.faces = triangulate_polygons(c.polygons);  // the flipped fans, in order
  }
  if (c.num_quads() == 0) c.polygons.resize(0, 4);  // triangles only: faces says it all
  if (warnings) warnings->insert(warnings->end(), r.warnings.begin(), r.warnings.end());
  return c;
}

Control load_cage(const std::string& path, std::vector<std::string>* warnings, const Mesh* mesh) {
  return make_cage(read_mesh(path), warnings, mesh);
}

Control make_box_cage(const Eigen::Vector3d& mn, const Eigen::Vector3d& mx, int n) {
  n = std::max(1, n);
  // Six faces, each an (n+1)^2 grid of points; shared points are welded by key.
  std::map<std::array<int, 3>, int> index;
  std::vector<Eigen::Vector3d> pts;
  auto point = [&](std::array<int, 3> g) {
    auto it = index.find(g);
    if (it != index.end()) return it->second;
    Eigen::Vector3d p;
    for (int k = 0; k < 3; ++k) p[k] = mn[k] + (mx[k] - mn[k]) * g[k] / n;
    pts.push_back(p);
    return index[g] = static_cast<int>(pts.size()) - 1;
  };
  std::vector<Eigen::Vector4i> quads;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) {
          auto g = [&](int da, int db) {
            std::array<int, 3> c{};
            c[axis] = side * n;
            c[u] = a + da;
            c[v] = b + db;
            return point(c);
          };
          const int p00 = g(0, 0), p10 = g(1, 0), p11 = g(1, 1), p01 = g(0, 1);
          // (u, v, axis) is right-handed: counter-clockwise in (u, v) faces +axis.
          if (side == 1) {
            quads.emplace_back(p00, p10, p11, p01);
          } else {
            quads.emplace_back(p00, p01, p11, p10);
          }
        }
    }
  Control c;
  c.points.resize(static_cast<long>(pts.size()), 3);
  for (size_t i = 0; i < pts.size(); ++i) c.points.row(static_cast<long>(i)) = pts[i].transpose();
  c.polygons.resize(static_cast<long>(quads.size()), 4);
  for (size_t i = 0; i < quads.size(); ++i) c.polygons.row(static_cast<long>(i)) = quads[i].transpose();
  c.faces = triangulate_polygons(c.polygons);
  return c;
}

Control make_ellipsoid_cage(const MatrixX3d& V, int slices, int stacks, double padding) {
  slices = std::max(3, slices);
  stacks = std::max(2, stacks);
  const Box box = bounding_box(V);
  const Eigen::Vector3d half =
      0.5 * box.extent() + Eigen::Vector3d::Constant(padding * box.diagonal());
  // sqrt(3) * half: the smooth ellipsoid through the box's corners; divided by
  // the cosines of the half angles so the flat faces lie outside it too.
  const double shrink = std::cos(M_PI / slices) * std::cos(M_PI / (2.0 * stacks));
  const Eigen::Vector3d radii = std::sqrt(3.0) * half / (shrink * shrink);
  const Eigen::Vector3d c = box.center();
  Control cage;
  const int n = slices * (stacks - 1) + 2;
  cage.points.resize(n, 3);
  cage.points.row(0) = (c + Eigen::Vector3d(0, 0, -radii.z())).transpose();
  for (int k = 1; k < stacks; ++k) {
    const double phi = M_PI * k / stacks - M_PI / 2;
    for (int s = 0; s < slices; ++s) {
      const double th = 2 * M_PI * s / slices;
      cage.points.row(1 + (k - 1) * slices + s) =
          (c + Eigen::Vector3d(radii.x() * std::cos(phi) * std::cos(th),
                               radii.y() * std::cos(phi) * std::sin(th), radii.z() * std::sin(phi)))
              .transpose();
    }
  }
  cage.points.row(n - 1) = (c + Eigen::Vector3d(0, 0, radii.z())).transpose();
  std::vector<Eigen::Vector3i> tris;
  auto ring = [&](int k, int s) { return 1 + (k - 1) * slices + (s % slices); };
  for (int s = 0; s < slices; ++s) tris.emplace_back(0, ring(1, s + 1), ring(1, s));
  for (int k = 1; k + 1 < stacks; ++k)
    for (int s = 0; s < slices; ++s) {
      tris.emplace_back(ring(k, s), ring(k, s + 1), ring(k + 1, s + 1));
      tris.emplace_back(ring(k, s), ring(k + 1, s + 1), ring(k + 1, s));
    }
  for (int s = 0; s < slices; ++s) tris.emplace_back(n - 1, ring(stacks - 1, s), ring(stacks - 1, s + 1));
  cage.faces.resize(static_cast<long>(tris.size()), 3);
  for (size_t i = 0; i < tris.size(); ++i) cage.faces.row(static_cast<long>(i)) = tris[i].transpose();
  return cage;
}

}  // namespace cd
