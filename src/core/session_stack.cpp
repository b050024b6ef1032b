// The several-cages part of a session file (see session.hpp's format):
// parent levels, local cages, their poses and edited rest shapes, and the
// replay through cd::bind_stack / cd::stack_deform.
#include <string>

#include "core/cage_stack.hpp"
#include "core/errors.hpp"
#include "core/io/mesh_io.hpp"
#include "core/session.hpp"
#include "core/session_json.hpp"

namespace cd::session_detail {
using nlohmann::json;

namespace {

json cage_to_json(const SessionCage& c, const std::string& session_path, bool absolute) {
  json j;
  j["path"] = store_path(c.path, session_path, absolute);
  j["kind"] = c.kind;
  j["method"] = c.method;
  j["options"] = options_to_json(c.bind_options);
  j["falloff"] = c.falloff;
  j["rest"] = points_to_json(c.rest_points);
  j["posed"] = points_to_json(c.posed_points);
  j["rest_edited"] = c.rest_edited;
  return j;
}

bool bool_field(const json& obj, const char* key, const std::string& file, const std::string& where) {
  const json* v = field(obj, key);
  if (!v) return false;
  if (!v->is_boolean()) bad(file, "\"" + where + "\" must be true or false");
  return v->get<bool>();
}

double falloff_field(const json& obj, const std::string& file, const std::string& where) {
  const double f = number_field(obj, "falloff", 0.0, file, where);
  if (!(f >= 0.0 && f <= 10.0)) bad(file, "\"" + where + "\" must be a number from 0 to 10");
  return f;
}

SessionCage cage_from_json(const json& j, const std::string& file, const std::string& where) {
  if (!j.is_object()) bad(file, "\"" + where + "\" must be a JSON object with a \"path\"");
  SessionCage c;
  const std::string path = string_field(j, "path", "", file, where + ".path");
  if (path.empty()) bad(file, "\"" + where + ".path\" names no cage file");
  c.path = resolve_path(path, file);
  c.kind = string_field(j, "kind", "cage", file, where + ".kind");
  if (c.kind != "cage" && c.kind != "lattice") bad(file, "\"" + where + ".kind\" must be \"cage\" or \"lattice\"");
  c.method = string_field(j, "method", "mvc", file, where + ".method");
  c.bind_options = options_from_json(object_at(j, "options", file, where + ".options"), file, where + ".options");
  c.falloff = falloff_field(j, file, where + ".falloff");
  if (field(j, "rest")) c.rest_points = points_from_json(j["rest"], file, where + ".rest");
  if (field(j, "posed")) c.posed_points = points_from_json(j["posed"], file, where + ".posed");
  c.rest_edited = bool_field(j, "rest_edited", file, where + ".rest_edited");
  if (c.rest_edited && c.rest_points.rows() == 0) bad(file, "\"" + where + ".rest_edited\" needs \"rest\" points");
  return c;
}

const Deformer& method_of(const std::string& name, const std::string& where) {
  const Deformer* d = find_deformer(name);
  if (!d) {
    std::string names;
    for (const Deformer* x : all_deformers()) names += (names.empty() ? "" : ", ") + std::string(x->name());
    throw InvalidInput(where + " uses the unknown method " + quote_excerpt(name) + "; this build has " + names + ".");
  }
  return *d;
}

StackCage stack_cage_of(const SessionCage& c) {
  StackCage out;
  out.name = c.path;
  out.method = &method_of(c.method, "the session's cage " + c.path);
  out.options = c.bind_options;
  out.rest = load_session_control(c.path, c.kind, *out.method, c.rest_points, c.rest_edited);
  if (c.posed_points.rows() > 0) {
    if (c.posed_points.rows() != out.rest.num_points())
      throw InvalidInput("the session poses " + std::to_string(c.posed_points.rows()) + " points of " + c.path +
                         " but it has " + std::to_string(out.rest.num_points()) + "; the pose belongs to another cage.");
    out.posed = c.posed_points;
  }
  out.falloff = c.falloff;
  return out;
}

}  // namespace

void stack_to_json(const Session& s, const std::string& session_path, bool absolute_paths, json& j) {
  if (!s.has_stack()) return;
  j["control"]["falloff"] = s.control_falloff;
  j["control"]["rest_edited"] = s.rest_edited;
  json levels = json::array();
  for (const auto& level : s.levels) {
    json cages = json::array();
    for (const SessionCage& c : level) cages.push_back(cage_to_json(c, session_path, absolute_paths));
    levels.push_back(cages);
  }
  j["levels"] = levels;
  json locals = json::array();
  for (const SessionCage& c : s.local_cages) locals.push_back(cage_to_json(c, session_path, absolute_paths));
  j["local_cages"] = locals;
}

void stack_from_json(const json& j, const std::string& file, Session& s) {
  if (const json* c = field(j, "control"); c && c->is_object()) {
    s.control_falloff = falloff_field(*c, file, "control.falloff");
    s.rest_edited = bool_field(*c, "rest_edited", file, "control.rest_edited");
  }
  const json& levels = array_field(j, "levels", file, "levels");
  for (std::size_t k = 0; k < levels.size(); ++k) {
    const std::string where = "levels[" + std::to_string(k) + "]";
    if (!levels[k].is_array() || levels[k].empty()) bad(file, "\"" + where + "\" must be a non-empty array of cages");
    std::vector<SessionCage> level;
    for (std::size_t c = 0; c < levels[k].size(); ++c)
      level.push_back(cage_from_json(levels[k][c], file, where + "[" + std::to_string(c) + "]"));
    s.levels.push_back(std::move(level));
  }
  const json& locals = array_field(j, "local_cages", file, "local_cages");
  for (std::size_t c = 0; c < locals.size(); ++c)
    s.local_cages.push_back(cage_from_json(locals[c], file, "local_cages[" + std::to_string(c) + "]"));
  if (s.has_stack() && s.control_kind == "none")
    bad(file, "the session has levels or local cages but no \"control\"; name the finest cage in \"control\"");
}

CageStack session_stack(const Session& s) {
  CageStack stack;
  for (const auto& level : s.levels) {
    std::vector<StackCage> cages;
    for (const SessionCage& c : level) cages.push_back(stack_cage_of(c));
    stack.levels.push_back(std::move(cages));
  }
  SessionCage main;
  main.path = s.control_path;
  main.kind = s.control_kind;
  main.method = s.method;
  main.bind_options = s.bind_options;
  main.falloff = s.control_falloff;
  main.rest_points = s.rest_points;
  main.posed_points = s.posed_points;
  main.rest_edited = s.rest_edited;
  std::vector<StackCage> finest{stack_cage_of(main)};
  for (const SessionCage& c : s.local_cages) finest.push_back(stack_cage_of(c));
  stack.levels.push_back(std::move(finest));
  return stack;
}

ReplayResult replay_stack_session(const Session& s, Progress& progress) {
  ReplayResult r;
  progress.set_stage("loading");
  r.mesh = read_mesh(s.mesh_path);
  const CageStack stack = session_stack(s);
  r.rest = stack.levels.back().front().rest;
  progress.set_stage("binding");
  const StackBinding b = bind_stack(stack, r.mesh, progress);
  stack_deform(b, stack, r.P);
  progress.set_stage("vector-field strokes");
  apply_strokes(r.P, s.strokes, &progress);
  progress.set(1.0);
  return r;
}

}  // namespace cd::session_detail
