#include "core/lattice.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "core/errors.hpp"
#include "core/geometry.hpp"
#include "core/io/atomic_file.hpp"

namespace cd {

namespace {

constexpr const char* kHeader = "# cagedeform lattice";

void check_dims(const std::array<int, 3>& dims, const std::string& what) {
  for (int a = 0; a < 3; ++a)
    if (dims[a] < 1 || dims[a] > kMaxLatticeCells)
      throw InvalidInput(what + " has " + std::to_string(dims[a]) + " cells along axis " +
                         "xyz"[a] + "; use 1 to " + std::to_string(kMaxLatticeCells) +
                         " cells per axis, e.g. --dims 4x4x4.");
}

}  // namespace

LatticeSpec fit_lattice(const MatrixX3d& V, const std::array<int, 3>& dims, double padding) {
  check_dims(dims, "the lattice");
  if (V.rows() == 0) throw InvalidInput("cannot fit a lattice to a mesh without vertices.");
  if (!(padding >= 0.0) || !std::isfinite(padding))
    throw InvalidInput("the lattice padding " + std::to_string(padding) +
                       " is not a non-negative number; use e.g. --padding 0.05.");
  const Box box = bounding_box(V);
  double pad = padding * box.diagonal();
  // A flat or point-like mesh still gets a lattice of positive volume.
  const double floor = 1e-3 * std::max(box.diagonal(), 1.0);
  LatticeSpec spec;
  spec.dims = dims;
  spec.origin = box.min.array() - pad;
  spec.extent = box.extent().array() + 2.0 * pad;
  for (int a = 0; a < 3; ++a)
    if (spec.extent[a] < floor) {
      spec.origin[a] -= 0.5 * (floor - spec.extent[a]);
      spec.extent[a] = floor;
    }
  return spec;
}

Eigen::Vector3d lattice_point(const LatticeSpec& spec, int i, int j, int k) {
  return spec.origin + Eigen::Vector3d(spec.extent[0] * i / spec.dims[0],
                                       spec.extent[1] * j / spec.dims[1],
                                       spec.extent[2] * k / spec.dims[2]);
}

Control make_lattice(const LatticeSpec& spec) {
  check_dims(spec.dims, "the lattice");
  Control c;
  c.lattice = spec;
  c.points.resize(spec.num_points(), 3);
  for (int k = 0; k <= spec.dims[2]; ++k)
    for (int j = 0; j <= spec.dims[1]; ++j)
      for (int i = 0; i <= spec.dims[0]; ++i)
        c.points.row(spec.index(i, j, k)) = lattice_point(spec, i, j, k).transpose();
  return c;
}

std::vector<std::pair<int, int>> lattice_edges(const LatticeSpec& spec) {
  std::vector<std::pair<int, int>> e;
  const auto& d = spec.dims;
  for (int k = 0; k <= d[2]; ++k)
    for (int j = 0; j <= d[1]; ++j)
      for (int i = 0; i <= d[0]; ++i) {
        const int p = spec.index(i, j, k);
        if (i < d[0]) e.emplace_back(p, spec.index(i + 1, j, k));
        if (j < d[1]) e.emplace_back(p, spec.index(i, j + 1, k));
        if (k < d[2]) e.emplace_back(p, spec.index(i, j, k + 1));
      }
  return e;
}

void write_lattice_obj(const std::string& path, const LatticeSpec& spec,
                       const MatrixX3d& points) {
  if (points.rows() != spec.num_points())
    throw InvalidInput("cannot write " + path + ": the lattice has " +
                       std::to_string(points.rows()) + " points but its dimensions need " +
                       std::to_string(spec.num_points()) + ".");
  const auto edges = lattice_edges(spec);
  write_file_atomically(path, [&](std::ostream& out) {
    out << std::setprecision(17);
    out << kHeader << " dims " << spec.dims[0] << ' ' << spec.dims[1] << ' ' << spec.dims[2]
        << " origin " << spec.origin[0] << ' ' << spec.origin[1] << ' ' << spec.origin[2]
        << " extent " << spec.extent[0] << ' ' << spec.extent[1] << ' ' << spec.extent[2] << '\n';
    out << "# FFD lattice of (l+1) x (m+1) x (n+1) points; point (i, j, k) is vertex\n"
           "# 1 + i + (l+1) * (j + (m+1) * k) (i fastest). Move the points, keep their\n"
           "# order, and pass the file as --pose.\n";
    out << "o lattice\n";
    for (int r = 0; r < points.rows(); ++r)
      out << "v " << points(r, 0) << ' ' << points(r, 1) << ' ' << points(r, 2) << '\n';
    for (const auto& [a, b] : edges) out << "l " << a + 1 << ' ' << b + 1 << '\n';
  });
}

namespace {

// Infers the dims of an axis-aligned regular grid of points, i fastest.
// Returns false when the points are not such a grid.
bool infer_grid(const MatrixX3d& P, LatticeSpec& spec) {
  const int n = static_cast<int>(P.rows());
  if (n < 8) return false;
  const double scale = (P.colwise().maxCoeff() - P.colwise().minCoeff()).norm();
  if (!(scale > 0)) return false;
  const double tol = 1e-5 * scale;  // files written with 6 significant digits still pass
  auto same = [&](int a, int b, int axis) { return std::abs(P(a, axis) - P(b, axis)) <= tol; };
  int nx = 1;
  while (nx < n && same(nx, 0, 1) && same(nx, 0, 2)) ++nx;
  int ny = 1;
  while (ny * nx < n && same(ny * nx, 0, 2)) ++ny;
  if (nx < 2 || ny < 2 || n % (nx * ny) != 0) return false;
  const int nz = n / (nx * ny);
  if (nz < 2) return false;
  spec.dims = {nx - 1, ny - 1, nz - 1};
  spec.origin = P.row(0).transpose();
  spec.extent = Eigen::Vector3d(P(nx - 1, 0), P(nx * (ny - 1), 1), P(nx * ny * (nz - 1), 2)) -
                spec.origin;
  return spec.extent.minCoeff() > 0;
}

}  // namespace

Control load_lattice(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != ".obj") {
    check_input_path(path);  // a missing or special file is named as such first
    throw InvalidInput(path + " is not an OBJ file; an FFD lattice is an OBJ of points and edges "
                       "(write one with `cagedeform lattice`).");
  }
  return parse_lattice(path, read_file(path));
}

bool is_lattice_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  for (int i = 0; i < 5 && std::getline(in, line); ++i)
    if (line.rfind(kHeader, 0) == 0) return true;
  return false;
}

Control parse_lattice(const std::string& path, const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::vector<Eigen::Vector3d> pts;
  std::optional<LatticeSpec> header;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.rfind(kHeader, 0) == 0) {
      std::istringstream h(line.substr(std::string(kHeader).size()));
      std::string w1, w2, w3;
      LatticeSpec s;
      h >> w1 >> s.dims[0] >> s.dims[1] >> s.dims[2] >> w2 >> s.origin[0] >> s.origin[1] >>
          s.origin[2] >> w3 >> s.extent[0] >> s.extent[1] >> s.extent[2];
      if (!h || w1 != "dims" || w2 != "origin" || w3 != "extent")
        throw InvalidInput(path + " line " + std::to_string(line_no) +
                           ": the '# cagedeform lattice' header is malformed; expected 'dims L M "
                           "N origin X Y Z extent X Y Z' (or remove the line to infer the grid).");
      check_dims(s.dims, path);
      if (!(s.extent.minCoeff() > 0))
        throw InvalidInput(path + ": the lattice header gives a non-positive extent.");
      header = s;
    } else if (line.size() > 2 && line[0] == 'v' && (line[1] == ' ' || line[1] == '\t')) {
      std::istringstream v(line.substr(2));
      Eigen::Vector3d p;
      v >> p[0] >> p[1] >> p[2];
      if (!v || !p.allFinite())
        throw InvalidInput(path + " line " + std::to_string(line_no) +
                           ": a vertex needs three finite coordinates.");
      pts.push_back(p);
    }
  }
  if (pts.empty())
    throw InvalidInput(path + " has no vertices; a lattice OBJ lists its points as 'v' lines "
                       "(write one with `cagedeform lattice`).");
  MatrixX3d P(static_cast<int>(pts.size()), 3);
  for (int r = 0; r < P.rows(); ++r) P.row(r) = pts[r].transpose();

  LatticeSpec spec;
  if (header) {
    spec = *header;
    if (spec.num_points() != P.rows())
      throw InvalidInput(path + " has " + std::to_string(P.rows()) + " points but its header " +
                         "says " + std::to_string(spec.dims[0]) + "x" +
                         std::to_string(spec.dims[1]) + "x" + std::to_string(spec.dims[2]) +
                         " cells, which need " + std::to_string(spec.num_points()) + ".");
  } else if (!infer_grid(P, spec)) {
    throw InvalidInput(path + " is not an FFD lattice: its points do not form an axis-aligned "
                       "regular grid listed i fastest; write the rest lattice with `cagedeform "
                       "lattice`.");
  } else {
    check_dims(spec.dims, path);
  }
  Control c = make_lattice(spec);
  const double tol =
      1e-3 * std::min({spec.extent[0] / spec.dims[0], spec.extent[1] / spec.dims[1],
                       spec.extent[2] / spec.dims[2]});
  const double err = (c.points - P).rowwise().norm().maxCoeff();
  if (err > tol)
    throw InvalidInput(path + " is not a rest lattice: its points are not on the regular " +
                       std::to_string(spec.dims[0]) + "x" + std::to_string(spec.dims[1]) + "x" +
                       std::to_string(spec.dims[2]) +
                       " grid (it may be posed); pass the rest lattice as --cage and the moved "
                       "one as --pose.");
  return c;
}

}  // namespace cd
