// The editor's document (document.hpp): setters that bump the revision once
// per change, and the edits History keeps applied to it.
#include "editor/document.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <tuple>

#include "core/cage.hpp"
#include "core/lattice.hpp"

namespace cd::editor {

const std::vector<ModeInfo>& modes() {
  static const std::vector<ModeInfo> m = {
      {Mode::Ffd, "ffd", "FFD lattice", "1"},
      {Mode::Mvc, "mvc", "Mean value (MVC)", "2"},
      {Mode::Harmonic, "harmonic", "Harmonic", "3"},
      {Mode::Green, "green", "Green", "4"},
      {Mode::VectorField, "vfield", "Vector field", "5"},
      {Mode::Qmvc, "qmvc", "Quad mean value (QMVC)", "6"},
      // Keys 1-6 index this list; the methods below have no key.
      {Mode::Qgc, "qgc", "Quad Green (QGC)", ""},
      {Mode::Wachspress, "wachspress", "Wachspress (convex)", ""},
      {Mode::Biharmonic, "biharmonic", "Biharmonic (Thiery et al.)", ""},
      {Mode::BiharmonicExact, "biharmonic_exact", "Biharmonic, exact normals", ""},
  };
  return m;
}
const ModeInfo& mode_info(Mode mode) {
  for (const auto& m : modes())
    if (m.mode == mode) return m;
  return modes()[1];
}

int ControlState::num_selected() const {
  return static_cast<int>(std::count(selected.begin(), selected.end(), char(1)));
}

namespace {

std::vector<std::pair<int, int>> triangle_cage_edges(const MatrixX3d& V, const MatrixX3i& F) {
  std::vector<std::tuple<int, int, int>> e;  // (a, b, face)
  e.reserve(static_cast<size_t>(F.rows()) * 3);
  for (int f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      int a = F(f, k), b = F(f, (k + 1) % 3);
      if (a > b) std::swap(a, b);
      e.emplace_back(a, b, f);
    }
  std::sort(e.begin(), e.end());
  auto normal = [&](int f) {
    const Eigen::Vector3d p0 = V.row(F(f, 0)), p1 = V.row(F(f, 1)), p2 = V.row(F(f, 2));
    const Eigen::Vector3d n = (p1 - p0).cross(p2 - p0);
    const double l = n.norm();
    return l > 0 ? Eigen::Vector3d(n / l) : n;
  };
  std::vector<std::pair<int, int>> out;
  for (size_t i = 0; i < e.size();) {
    size_t j = i;
    while (j < e.size() && std::get<0>(e[j]) == std::get<0>(e[i]) && std::get<1>(e[j]) == std::get<1>(e[i])) ++j;
    const bool flat = (j - i == 2) && normal(std::get<2>(e[i])).dot(normal(std::get<2>(e[i + 1]))) > 1.0 - 1e-9;
    if (!flat) out.emplace_back(std::get<0>(e[i]), std::get<1>(e[i]));
    i = j;
  }
  return out;
}

bool same_points(const MatrixX3d& a, const MatrixX3d& b) { return a.rows() == b.rows() && a == b; }

// field = v; false, and no change, when it already is v.
template <class T>
bool assign(T& field, const T& v) {
  if (field == v) return false;
  field = v;
  return true;
}

}  // namespace

std::vector<std::pair<int, int>> cage_edges(const Control& cage) {
  return cage.num_quads() > 0 ? polygon_edges(cage) : triangle_cage_edges(cage.points, cage.faces);
}

void Document::set_mesh(std::shared_ptr<const Mesh> m, std::string name) {
  mesh = std::move(m);
  mesh_name = std::move(name);
  cage = ControlState{};
  lattice = ControlState{};
  locals.clear();
  vf_strokes.clear();
  touch();
}

int Document::add_local(std::shared_ptr<const Control> rest, SessionCage meta) {
  LocalCage c;
  c.state.rest = std::move(rest);
  c.state.posed = c.state.rest->points;
  if (meta.posed_points.rows() == c.state.size()) c.state.posed = meta.posed_points;
  c.state.edges =
      c.state.rest->is_lattice() ? lattice_edges(*c.state.rest->lattice) : polygon_edges(*c.state.rest);
  c.state.selected.assign(c.state.size(), 0);
  c.state.version = ++local_serial_;
  c.state.source = meta.path;
  c.applied = MatrixX3d::Zero(c.state.size(), 3);
  c.meta = std::move(meta);
  locals.push_back(std::move(c));
  touch();
  return static_cast<int>(locals.size()) - 1;
}

void Document::remove_local(int i) {
  if (i < 0 || i >= static_cast<int>(locals.size())) return;
  locals.erase(locals.begin() + i);
  touch();
}

void Document::clear_locals() {
  if (locals.empty()) return;
  locals.clear();
  touch();
}

bool Document::set_local_falloff(int i, double f) {
  if (i < 0 || i >= static_cast<int>(locals.size())) return false;
  return assign(locals[i].meta.falloff, f) && bumped(true);
}

MatrixX3d Document::follow_coarse(int i, const MatrixX3d& from_coarse) {
  LocalCage& c = locals.at(i);
  if (from_coarse.rows() != c.state.size()) return MatrixX3d::Zero(c.state.size(), 3);
  const MatrixX3d delta = from_coarse - c.applied;
  if (delta.cwiseAbs().maxCoeff() == 0.0) return delta;
  set_points(c.state, c.state.posed + delta);
  c.applied = from_coarse;
  return delta;
}

LocalCage* Document::local(std::uint64_t version) {
  for (LocalCage& c : locals)
    if (c.state.version == version) return &c;
  return nullptr;
}

void Document::set_control(Which w, std::shared_ptr<const Control> rest, std::vector<std::pair<int, int>> edges,
                           std::string source, bool keep_pose) {
  ControlState& c = control(w);
  const bool keep = keep_pose && rest && c.size() == rest->points.rows();
  c.rest = std::move(rest);
  if (!keep) {
    c.posed = c.rest ? c.rest->points : MatrixX3d();
    c.selected.assign(c.size(), 0);
  }
  c.edges = std::move(edges);
  c.version++;
  c.source = std::move(source);
  touch();
}

void Document::remove_control(Which w) {
  ControlState& c = control(w);
  const std::uint64_t version = c.version + 1;
  c = ControlState{};
  c.version = version;
  touch();
}

bool Document::set_pose(Which w, const MatrixX3d& posed) { return set_points(control(w), posed); }

bool Document::set_points(ControlState& c, const MatrixX3d& posed) {
  if (posed.rows() != c.posed.rows() || same_points(posed, c.posed)) return false;
  c.posed = posed;
  touch();
  return true;
}

std::optional<Edit> Document::pose_edit(Which w, const MatrixX3d& posed, std::string label) {
  const ControlState& c = control(w);
  MatrixX3d before = c.posed;
  if (!set_pose(w, posed)) return std::nullopt;
  return Edit{w, c.version, std::move(before), c.posed, std::move(label), nullptr, nullptr, nullptr, nullptr};
}

void Document::set_strokes(std::vector<VfStroke> strokes) {
  vf_strokes = std::move(strokes);
  touch();
}

void Document::add_stroke(VfStroke s) {
  vf_strokes.push_back(std::move(s));
  touch();
}

void Document::set_track(KeyframeTrack t) {
  track = std::move(t);
  touch_settings();
}

bool Document::set_interpolation(Interpolation i) {
  if (track.interpolation() == i) return false;
  track.set_interpolation(i);
  touch_settings();
  return true;
}


bool Document::set_mode(Mode m) { return assign(mode, m) && bumped(true); }
bool Document::set_grid(int cells) { return assign(grid, cells) && bumped(false); }
bool Document::set_basis(int b) { return assign(basis, b) && bumped(false); }
bool Document::set_lattice_padding(float p) { return assign(lattice_padding, p) && bumped(false); }
bool Document::set_lattice_dims(const std::array<int, 3>& dims) {
  if (std::equal(dims.begin(), dims.end(), lattice_dims)) return false;
  std::copy(dims.begin(), dims.end(), lattice_dims);
  touch_settings();
  return true;
}

bool Document::apply(const Edit& e, bool redo) {
  switch (e.which) {
    case Which::Cage:
    case Which::Lattice:
    case Which::Parent: {
      const ControlState& c = control(e.which);
      const MatrixX3d& p = redo ? e.after : e.before;
      if (e.version != c.version || p.rows() != c.posed.rows()) return false;
      if (!set_pose(e.which, p)) touch();  // the edit applied; the state it names is the same
      return true;
    }
    case Which::Local: {
      LocalCage* c = local(e.version);
      const MatrixX3d& p = redo ? e.after : e.before;
      if (!c || p.rows() != c->state.size()) return false;
      if (!set_points(c->state, p)) touch();
      return true;
    }
    case Which::Keys: {
      const auto& t = redo ? e.track_after : e.track_before;
      if (!t) return false;
      set_track(*t);
      return true;
    }
    case Which::Mesh: {
      const auto& s = redo ? e.strokes_after : e.strokes_before;
      if (!s || !mesh || (redo ? e.after : e.before).rows() != mesh->num_vertices()) return false;
      set_strokes(*s);
      return true;
    }
    default: return false;
  }
}

}  // namespace cd::editor
