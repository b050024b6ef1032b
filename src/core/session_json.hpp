#pragma once
// The typed JSON access shared by the session reader and writer
// (session.cpp, session_stack.cpp): every error names the session file and
// the field by its path ("method.options.grid") and says what it must be.
#include <nlohmann/json.hpp>
#include <string>

#include "core/cage_stack.hpp"
#include "core/deformer.hpp"
#include "core/session.hpp"

namespace cd::session_detail {

[[noreturn]] void bad(const std::string& file, const std::string& what);
const nlohmann::json* field(const nlohmann::json& obj, const char* key);
const nlohmann::json& object_at(const nlohmann::json& obj, const char* key, const std::string& file,
                                const std::string& where);
const nlohmann::json& array_field(const nlohmann::json& obj, const char* key, const std::string& file,
                                  const std::string& where);
int int_field(const nlohmann::json& obj, const char* key, int def, long long lo, long long hi,
              const std::string& file, const std::string& where);
double number_field(const nlohmann::json& obj, const char* key, double def, const std::string& file,
                    const std::string& where);
std::string string_field(const nlohmann::json& obj, const char* key, const std::string& def,
                         const std::string& file, const std::string& where);
nlohmann::json points_to_json(const MatrixX3d& P);
MatrixX3d points_from_json(const nlohmann::json& j, const std::string& file, const std::string& where);
// A path as stored in the session file (relative to its folder unless absolute).
std::string store_path(const std::string& p, const std::string& session_path, bool absolute);
// A stored path resolved against the session file's folder.
std::string resolve_path(const std::string& p, const std::string& session_path);
nlohmann::json options_to_json(const BindOptions& o);
BindOptions options_from_json(const nlohmann::json& o, const std::string& file, const std::string& where);

// The several-cages part of a session (session_stack.cpp): writes "levels",
// "local_cages" and "control.falloff" into j when s has them.
void stack_to_json(const Session& s, const std::string& session_path, bool absolute_paths, nlohmann::json& j);
// Reads them from j into s.
void stack_from_json(const nlohmann::json& j, const std::string& file, Session& s);
// The stack of a session: its levels, then the finest level's control and
// local cages, loaded from their files (InvalidInput as replay_session).
CageStack session_stack(const Session& s);
// replay_session for a session with parent levels or local cages.
ReplayResult replay_stack_session(const Session& s, Progress& progress);
// The rest control of a session cage file, checked against the rest points
// the session saved (InvalidInput when the file changed since); with
// rest_edited the saved rest points replace the file's (same count).
Control load_session_control(const std::string& path, const std::string& kind, const Deformer& method,
                             const MatrixX3d& saved_rest, bool rest_edited);

}  // namespace cd::session_detail
