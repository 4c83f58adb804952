#include "launch/launch_status.hpp"

#include <fstream>

namespace tdswitch::launch {

namespace {

std::string optional_string(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end()) return "";
  if (!it->is_string()) throw NodeStatusError(std::string("\"") + key + "\" is not a string");
  return it->get<std::string>();
}

}  // namespace

void from_json(const nlohmann::json& j, NodeStatus& s) {
  if (!j.is_object()) throw NodeStatusError("not a JSON object");
  if (!j.contains("status") && !j.contains("error")) throw NodeStatusError("neither \"status\" nor \"error\"");
  s.error = optional_string(j, "error");
  s.status = j.contains("status") ? optional_string(j, "status") : "failed";
}

std::optional<NodeStatus> read_node_status(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  try {
    return nlohmann::json::parse(in).get<NodeStatus>();
  } catch (const std::exception& e) {  // nlohmann's parse_error and from_json's NodeStatusError
    throw NodeStatusError("status file " + path.string() + ": " + e.what());
  }
}

}  // namespace tdswitch::launch
