#include "core/session.hpp"

#include <algorithm>
#include <limits>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <functional>

#include "core/cage.hpp"
#include "core/errors.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/mesh_io.hpp"
#include "core/lattice.hpp"
#include "core/session_json.hpp"

namespace cd {
namespace fs = std::filesystem;
using nlohmann::json;

namespace session_detail {

json points_to_json(const MatrixX3d& P) {
  json a = json::array();
  for (int i = 0; i < P.rows(); ++i) a.push_back({P(i, 0), P(i, 1), P(i, 2)});
  return a;
}

json vec_to_json(const Eigen::Vector3d& v) { return json::array({v[0], v[1], v[2]}); }

// Errors while reading name the session file and the JSON location.
[[noreturn]] void bad(const std::string& file, const std::string& what) {
  throw InvalidInput(file + ": " + what + "; fix or re-save the session.");
}

// Typed access to the fields of a JSON object; every error names the field by
// its path in the file ("method.options.grid") and says what it must be.
const json* field(const json& obj, const char* key) {
  const auto it = obj.find(key);
  return it == obj.end() ? nullptr : &*it;
}

const json& object_at(const json& obj, const char* key, const std::string& file,
                      const std::string& where) {
  static const json empty = json::object();
  const json* v = field(obj, key);
  if (!v) return empty;
  if (!v->is_object()) bad(file, "\"" + where + "\" must be a JSON object");
  return *v;
}

bool to_integer(const json& v, long long lo, long long hi, long long& out) {
  if (v.is_number_unsigned()) {
    const auto u = v.get<unsigned long long>();
    if (u > static_cast<unsigned long long>(hi)) return false;
    out = static_cast<long long>(u);
  } else if (v.is_number_integer()) {
    out = v.get<long long>();
  } else {
    return false;
  }
  return out >= lo && out <= hi;
}

int int_field(const json& obj, const char* key, int def, long long lo, long long hi,
              const std::string& file, const std::string& where) {
  const json* v = field(obj, key);
  if (!v) return def;
  long long out = 0;
  if (!to_integer(*v, lo, hi, out))
    bad(file, "\"" + where + "\" must be an integer from " + std::to_string(lo) + " to " +
                  std::to_string(hi));
  return static_cast<int>(out);
}

double number_field(const json& obj, const char* key, double def, const std::string& file,
                    const std::string& where) {
  const json* v = field(obj, key);
  if (!v) return def;
  if (!v->is_number()) bad(file, "\"" + where + "\" must be a number");
  return v->get<double>();
}

// A string field; control characters (a NUL would cut the message) refused.
std::string string_field(const json& obj, const char* key, const std::string& def,
                         const std::string& file, const std::string& where) {
  const json* v = field(obj, key);
  if (!v) return def;
  if (!v->is_string()) bad(file, "\"" + where + "\" must be a string");
  std::string out = v->get<std::string>();
  for (const unsigned char c : out)
    if (c < 0x20 || c == 0x7f) bad(file, "\"" + where + "\" contains a control character");
  return out;
}

const json& array_field(const json& obj, const char* key, const std::string& file,
                        const std::string& where) {
  static const json empty = json::array();
  const json* v = field(obj, key);
  if (!v) return empty;
  if (!v->is_array()) bad(file, "\"" + where + "\" must be an array");
  return *v;
}

Eigen::Vector3d vec_from_json(const json& j, const std::string& file, const std::string& where) {
  if (!j.is_array() || j.size() != 3) bad(file, "\"" + where + "\" must be an array of three numbers");
  Eigen::Vector3d v;
  for (int c = 0; c < 3; ++c) {
    if (!j[c].is_number()) bad(file, "\"" + where + "\" must be an array of three numbers");
    v[c] = j[c].get<double>();
  }
  return v;
}

MatrixX3d points_from_json(const json& j, const std::string& file, const std::string& where) {
  if (!j.is_array()) bad(file, "\"" + where + "\" must be an array of [x, y, z] points");
  MatrixX3d P(Eigen::Index(j.size()), 3);
  for (std::size_t i = 0; i < j.size(); ++i)
    P.row(Eigen::Index(i)) = vec_from_json(j[i], file, where + "[" + std::to_string(i) + "]");
  return P;
}

// The deepest nesting of arrays and objects in JSON text (strings skipped),
// found before parsing so that no recursive copy or dump meets a deep tree.
int json_depth(const std::string& text, int stop_at) {
  int depth = 0, deepest = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
      if (deepest > stop_at) return deepest;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return deepest;
}

std::string folder_of(const std::string& session_path) {
  fs::path dir = fs::absolute(fs::path(session_path)).parent_path();
  return dir.string();
}

std::string store_path(const std::string& p, const std::string& session_path, bool absolute) {
  if (p.empty()) return p;
  const fs::path abs = fs::absolute(fs::path(p)).lexically_normal();
  if (absolute) return abs.generic_string();
  const fs::path rel = abs.lexically_relative(fs::path(folder_of(session_path)));
  return rel.empty() ? abs.generic_string() : rel.generic_string();
}

std::string resolve_path(const std::string& p, const std::string& session_path) {
  if (p.empty()) return p;
  const fs::path q(p);
  if (q.is_absolute()) return q.lexically_normal().string();
  return (fs::path(folder_of(session_path)) / q).lexically_normal().string();
}

json stroke_to_json(const VfStroke& s) {
  json tool;
  tool["kind"] = std::string(vf_tool_kind_name(s.start.kind));
  tool["center"] = vec_to_json(s.start.center);
  tool["r_inner"] = s.start.r_inner;
  tool["r_outer"] = s.start.r_outer;
  tool["axis"] = vec_to_json(s.start.axis);
  if (s.start.has_pivot()) tool["pivot"] = vec_to_json(s.start.pivot);
  json steps = json::array();
  for (const VfStep& st : s.steps) steps.push_back({{"move", vec_to_json(st.move)}, {"angle", st.angle}});
  return {{"tool", tool}, {"steps", steps}};
}

VfStroke stroke_from_json(const json& j, const std::string& file, const std::string& where) {
  if (!j.is_object()) bad(file, "\"" + where + "\" must be an object with a \"tool\"");
  const json* tp = field(j, "tool");
  if (!tp || !tp->is_object()) bad(file, "\"" + where + ".tool\" must be a JSON object");
  const json& t = *tp;
  const std::string tw = where + ".tool";
  VfStroke s;
  try {
    s.start.kind = parse_vf_tool_kind(string_field(t, "kind", "translate", file, tw + ".kind"));
    if (!field(t, "center")) bad(file, "\"" + tw + ".center\" is missing");
    s.start.center = vec_from_json(t["center"], file, tw + ".center");
    if (!field(t, "r_inner") || !field(t, "r_outer"))
      bad(file, "\"" + tw + "\" needs \"r_inner\" and \"r_outer\"");
    s.start.r_inner = number_field(t, "r_inner", 0.0, file, tw + ".r_inner");
    s.start.r_outer = number_field(t, "r_outer", 0.0, file, tw + ".r_outer");
    if (field(t, "axis")) s.start.axis = vec_from_json(t["axis"], file, tw + ".axis");
    if (field(t, "pivot")) s.start.pivot = vec_from_json(t["pivot"], file, tw + ".pivot");
    validate_vf_tool(s.start);
    const json& steps = array_field(j, "steps", file, where + ".steps");
    for (std::size_t i = 0; i < steps.size(); ++i) {
      const std::string sw = where + ".steps[" + std::to_string(i) + "]";
      if (!steps[i].is_object()) bad(file, "\"" + sw + "\" must be a JSON object");
      VfStep step;
      if (field(steps[i], "move")) step.move = vec_from_json(steps[i]["move"], file, sw + ".move");
      step.angle = number_field(steps[i], "angle", 0.0, file, sw + ".angle");
      validate_vf_step(step);
      s.steps.push_back(step);
    }
  } catch (const InvalidInput& e) {
    const std::string what = e.what();
    if (what.rfind(file, 0) == 0) throw;
    bad(file, where + ": " + what);
  }
  return s;
}

// Version 0 -> version 1: flat fields, a "pose" array, no rest points.
json migrate_v0(const json& j, const std::string& file) {
  json out;
  out["format"] = "cagedeform-session";
  out["format_version"] = 1;
  out["mesh"] = {{"path", string_field(j, "mesh", "", file, "mesh")}};
  const std::string method = string_field(j, "method", "mvc", file, "method");
  const std::string cage = string_field(j, "cage", "", file, "cage");
  json control;
  control["path"] = cage;
  control["kind"] = cage.empty() ? "none" : (method == "ffd" ? "lattice" : "cage");
  if (field(j, "pose")) control["posed"] = j["pose"];
  out["control"] = control;
  json options = json::object();
  if (field(j, "grid")) options["grid"] = j["grid"];
  if (field(j, "basis")) options["basis"] = j["basis"];
  out["method"] = {{"name", method}, {"options", options}};
  return out;
}

json options_to_json(const BindOptions& o) {
  return {{"grid", o.grid}, {"basis", o.basis}, {"prune_threshold", o.prune_threshold}, {"threads", o.threads}};
}

BindOptions options_from_json(const json& o, const std::string& file, const std::string& where) {
  BindOptions b;
  b.grid = int_field(o, "grid", b.grid, 1, 4096, file, where + ".grid");
  b.basis = string_field(o, "basis", b.basis, file, where + ".basis");
  b.prune_threshold = number_field(o, "prune_threshold", b.prune_threshold, file, where + ".prune_threshold");
  b.threads = int_field(o, "threads", b.threads, 0, 4096, file, where + ".threads");
  return b;
}

}  // namespace session_detail
using namespace session_detail;

json session_to_json(const Session& s, const std::string& session_path, bool absolute_paths) {
  json j;
  j["format"] = "cagedeform-session";
  j["format_version"] = kSessionFormatVersion;
  j["mesh"] = {{"path", store_path(s.mesh_path, session_path, absolute_paths)}};
  json control;
  control["path"] = store_path(s.control_path, session_path, absolute_paths);
  control["kind"] = s.control_path.empty() ? "none" : s.control_kind;
  control["rest"] = points_to_json(s.rest_points);
  control["posed"] = points_to_json(s.posed_points);
  j["control"] = control;
  j["method"] = {{"name", s.method}, {"options", options_to_json(s.bind_options)}};
  json strokes = json::array();
  for (const VfStroke& st : s.strokes) strokes.push_back(stroke_to_json(st));
  j["vector_field"] = {{"strokes", strokes}};
  json keys = json::array();
  for (const Keyframe& k : s.keyframes.keys())
    keys.push_back({{"frame", k.frame}, {"points", points_to_json(k.points)}});
  j["keyframes"] = {{"interpolation", interpolation_name(s.keyframes.interpolation())},
                    {"keys", keys}};
  j["camera"] = s.camera.is_null() ? json::object() : s.camera;
  stack_to_json(s, session_path, absolute_paths, j);
  return j;
}

Session session_from_json(const json& j0, const std::string& file) {
  if (!j0.is_object()) bad(file, "the file is not a JSON object");
  if (const json* f = field(j0, "format"); f && *f != "cagedeform-session")
    throw InvalidInput(file + " is not a cagedeform session (its \"format\" is " +
                       excerpt(f->dump()) + "); open a session file saved by cagedeform.");
  const int version = int_field(j0, "format_version", 0, 0, 1 << 30, file, "format_version");
  if (version > kSessionFormatVersion)
    throw InvalidInput(file + " was written by a newer cagedeform (session format version " +
                       std::to_string(version) + "; this build reads up to version " +
                       std::to_string(kSessionFormatVersion) + "); update cagedeform to open it.");
  const json migrated = version == 0 ? migrate_v0(j0, file) : json();
  const json& j = version == 0 ? migrated : j0;

  Session s;
  s.loaded_version = version;
  try {
    const json& mesh = object_at(j, "mesh", file, "mesh");
    const std::string mesh_path = string_field(mesh, "path", "", file, "mesh.path");
    if (mesh_path.empty()) bad(file, "the session names no mesh (\"mesh\": {\"path\": ...})");
    s.mesh_path = resolve_path(mesh_path, file);
    if (field(j, "control")) {
      const json& c = object_at(j, "control", file, "control");
      s.control_path = resolve_path(string_field(c, "path", "", file, "control.path"), file);
      s.control_kind = string_field(c, "kind", s.control_path.empty() ? "none" : "cage", file,
                                    "control.kind");
      if (s.control_kind != "cage" && s.control_kind != "lattice" && s.control_kind != "none")
        bad(file, "\"control.kind\" must be \"cage\", \"lattice\" or \"none\"");
      if (s.control_kind == "none") s.control_path.clear();
      if (field(c, "rest")) s.rest_points = points_from_json(c["rest"], file, "control.rest");
      if (field(c, "posed")) s.posed_points = points_from_json(c["posed"], file, "control.posed");
    } else {
      s.control_kind = "none";
    }
    const json& m = object_at(j, "method", file, "method");
    s.method = string_field(m, "name", "mvc", file, "method.name");
    s.bind_options = options_from_json(object_at(m, "options", file, "method.options"), file, "method.options");
    const json& vf = object_at(j, "vector_field", file, "vector_field");
    const json& st = array_field(vf, "strokes", file, "vector_field.strokes");
    for (std::size_t i = 0; i < st.size(); ++i)
      s.strokes.push_back(stroke_from_json(st[i], file, "vector_field.strokes[" + std::to_string(i) + "]"));
    const json& k = object_at(j, "keyframes", file, "keyframes");
    s.keyframes.set_interpolation(
        parse_interpolation(string_field(k, "interpolation", "linear", file, "keyframes.interpolation")));
    const json& keys = array_field(k, "keys", file, "keyframes.keys");
    for (std::size_t i = 0; i < keys.size(); ++i) {
      const std::string kw = "keyframes.keys[" + std::to_string(i) + "]";
      if (!keys[i].is_object() || !field(keys[i], "frame") || !field(keys[i], "points"))
        bad(file, "\"" + kw + "\" must be an object with \"frame\" and \"points\"");
      const int frame = int_field(keys[i], "frame", 0, -kMaxFrameNumber, kMaxFrameNumber, file,
                                  kw + ".frame");
      s.keyframes.set_key(frame, points_from_json(keys[i]["points"], file, kw + ".points"));
    }
    if (const json* cam = field(j, "camera")) s.camera = *cam;
    stack_from_json(j, file, s);
  } catch (const json::exception&) {
    bad(file, "a field has the wrong type");
  } catch (const InvalidInput& e) {
    const std::string what = e.what();
    if (what.rfind(file, 0) == 0) throw;
    bad(file, what);
  }
  return s;
}

void save_session(const std::string& path, const Session& s) {
  const json j = session_to_json(s, path);
  write_file_atomically(path, [&](std::ostream& out) { out << j.dump(2) << "\n"; });
}

Session load_session(const std::string& path) {
  check_input_path(path);
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (!ec && size > kMaxSessionBytes)
    throw InvalidInput(path + " is " + std::to_string(size / 1000000) + " MB, more than the " +
                       std::to_string(kMaxSessionBytes / 1000000) +
                       " MB a session may have; it is not a cagedeform session or it was damaged.");
  return parse_session(path, read_file(path));
}

Session parse_session(const std::string& path, const std::string& text) {
  if (text.size() > kMaxSessionBytes)
    throw InvalidInput(path + " is " + std::to_string(text.size() / 1000000) + " MB, more than the " +
                       std::to_string(kMaxSessionBytes / 1000000) +
                       " MB a session may have; it is not a cagedeform session or it was damaged.");
  if (json_depth(text, kMaxSessionDepth) > kMaxSessionDepth)
    throw InvalidInput(path + " nests arrays or objects more than " + std::to_string(kMaxSessionDepth) +
                       " deep; it is not a cagedeform session or it was damaged.");
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    // Line and column of the byte where parsing stopped.
    const std::size_t at = std::min<std::size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
    const std::size_t line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(at), '\n');
    const std::size_t nl = text.rfind('\n', at == 0 ? 0 : at - 1);
    const std::size_t column = nl == std::string::npos || at == 0 ? at + 1 : at - nl;
    throw InvalidInput(path + " is not valid JSON (line " + std::to_string(line) + ", column " +
                       std::to_string(column) +
                       "); it is not a cagedeform session or it was damaged.");
  } catch (const json::exception&) {
    throw InvalidInput(path + " holds a number too large for a double (such as 1e400); "
                       "fix or re-save the session.");
  }
  return session_from_json(j, path);
}

Control session_detail::load_session_control(const std::string& path, const std::string& kind,
                                             const Deformer& method, const MatrixX3d& saved_rest,
                                             bool rest_edited) {
  Control rest = method.needs_lattice() || kind == "lattice" ? load_lattice(path) : load_cage(path);
  if (rest_edited) {
    if (saved_rest.rows() != rest.points.rows())
      throw InvalidInput(path + " has " + std::to_string(rest.points.rows()) + " points but the session's edited rest has " +
                         std::to_string(saved_rest.rows()) + "; restore the cage file the session was made with.");
    rest.points = saved_rest;
  } else if (saved_rest.rows() > 0) {
    const double scale = std::max(1.0, rest.points.cwiseAbs().maxCoeff());
    if (saved_rest.rows() != rest.points.rows() || (saved_rest - rest.points).cwiseAbs().maxCoeff() > 1e-6 * scale)
      throw InvalidInput(path +
                         " changed since the session was saved (its rest points differ); "
                         "restore that file or re-pose and save the session again.");
  }
  return rest;
}

ReplayResult replay_session(const Session& s, Progress& progress) {
  if (s.has_stack()) return replay_stack_session(s, progress);
  ReplayResult r;
  progress.set_stage("loading");
  r.mesh = read_mesh(s.mesh_path);
  if (s.control_kind != "none" && !s.control_path.empty()) {
    const Deformer* d = find_deformer(s.method);
    if (!d) {
      std::string names;
      for (const Deformer* x : all_deformers()) names += (names.empty() ? "" : ", ") + std::string(x->name());
      throw InvalidInput("the session uses the unknown method " + quote_excerpt(s.method) + "; this build has " +
                         names + ".");
    }
    r.rest = load_session_control(s.control_path, s.control_kind, *d, s.rest_points, s.rest_edited);
    Control posed = r.rest;
    if (s.posed_points.rows() > 0) {
      if (s.posed_points.rows() != r.rest.points.rows())
        throw InvalidInput("the session poses " + std::to_string(s.posed_points.rows()) +
                           " control points but " + s.control_path + " has " +
                           std::to_string(r.rest.points.rows()) + "; the pose belongs to another cage.");
      posed.points = s.posed_points;
    }
    progress.set_stage("binding");
    r.binding = d->bind(r.mesh, r.rest, s.bind_options, progress);
    d->deform(r.binding, posed, r.P);
  } else {
    r.P = r.mesh.V;
  }
  progress.set_stage("vector-field strokes");
  apply_strokes(r.P, s.strokes, &progress);
  progress.set(1.0);
  return r;
}

// ------------------------------------------------------------ recovery

std::string recovery_dir() {
  if (const char* d = std::getenv("CAGEDEFORM_STATE_DIR"); d && *d)
    return (fs::path(d) / "recovery").string();
  if (const char* d = std::getenv("XDG_STATE_HOME"); d && *d)
    return (fs::path(d) / "cagedeform" / "recovery").string();
  const char* home = std::getenv("HOME");
  return (fs::path(home && *home ? home : "/tmp") / ".local" / "state" / "cagedeform" / "recovery")
      .string();
}

std::string recovery_path(const std::string& session_path) {
  std::string stem = "untitled";
  std::size_t h = 0;
  if (!session_path.empty()) {
    const fs::path abs = fs::absolute(fs::path(session_path)).lexically_normal();
    stem = abs.stem().string();
    h = std::hash<std::string>{}(abs.string());
  }
  char hex[32];
  std::snprintf(hex, sizeof hex, "%016zx", h);
  return (fs::path(recovery_dir()) / (stem + "-" + hex + ".recovery.json")).string();
}

namespace {
std::string now_iso8601() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}
}  // namespace

std::string write_recovery(const Session& s, const std::string& session_path) {
  const std::string path = recovery_path(session_path);
  std::error_code ec;
  fs::create_directories(fs::path(path).parent_path(), ec);
  if (ec)
    throw IOError("cannot create the recovery folder " + fs::path(path).parent_path().string() +
                  " (" + ec.message() + "); set XDG_STATE_HOME to a writable folder.");
  json j = session_to_json(s, path, /*absolute_paths=*/true);
  j["recovery"] = {{"source", session_path.empty() ? std::string()
                                                   : fs::absolute(session_path).lexically_normal().string()},
                   {"saved_at", now_iso8601()}};
  write_file_atomically(path, [&](std::ostream& out) { out << j.dump(1) << "\n"; });
  return path;
}

std::vector<RecoveryInfo> find_recoveries() {
  std::vector<std::pair<fs::file_time_type, RecoveryInfo>> found;
  std::error_code ec;
  const fs::path dir(recovery_dir());
  if (!fs::is_directory(dir, ec)) return {};
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() < 14 || name.substr(name.size() - 14) != ".recovery.json") continue;
    RecoveryInfo info;
    info.path = entry.path().string();
    try {
      const std::string text = read_file(info.path);
      if (json_depth(text, kMaxSessionDepth) > kMaxSessionDepth) continue;
      const json j = json::parse(text);
      if (j.contains("recovery")) {
        info.source = j["recovery"].value("source", std::string());
        info.saved_at = j["recovery"].value("saved_at", std::string());
      }
    } catch (const std::exception&) {
      continue;  // a damaged copy is not offered
    }
    const auto when = fs::last_write_time(entry.path(), ec);
    if (!info.source.empty()) {
      std::error_code ec2;
      const auto src_time = fs::last_write_time(info.source, ec2);
      if (!ec2 && src_time > when) continue;  // saved after the autosave
    }
    found.emplace_back(when, info);
  }
  std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<RecoveryInfo> out;
  for (auto& f : found) out.push_back(std::move(f.second));
  return out;
}

void discard_recovery(const std::string& path) {
  std::error_code ec;
  fs::remove(path, ec);
}

void Autosaver::mark_changed(std::chrono::steady_clock::time_point now) {
  if (!dirty_) since_ = now;
  dirty_ = true;
}

void Autosaver::mark_saved() {
  dirty_ = false;
  discard_recovery(recovery_path(session_path_));
  last_path_.clear();
}

double Autosaver::seconds_until_due(std::chrono::steady_clock::time_point now) const {
  if (!dirty_) return std::numeric_limits<double>::infinity();
  return std::max(0.0, interval_ - std::chrono::duration<double>(now - since_).count());
}

bool Autosaver::tick(const Session& s, std::chrono::steady_clock::time_point now) {
  if (seconds_until_due(now) > 0.0) return false;  // nothing unsaved, or not due yet
  last_path_ = write_recovery(s, session_path_);
  since_ = now;
  return true;
}

}  // namespace cd
