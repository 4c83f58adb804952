#pragma once
// How a node says it ended: its status file, read back by tdswitch-launch instead of its log.
// Controllers and switches write OUT/nodes/<role>.json (experiments/run_output.hpp,
// write_node_summary): {"role", "run", "status", "dropped", and "error" when they failed with a
// message}. The plant writes OUT/summary.failed.json after a failure (deploy/plant_summary.hpp):
// the file's name says "failed", and it holds "error" but no "status". No DDS.
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

namespace tdswitch::launch {

struct NodeStatus {
  std::string status;  // "complete", "failed" or "interrupted"
  std::string error;   // the node's own words; empty when it gave none
};

// Refuses (NodeStatusError) a value that is not an object, a "status" or "error" that is not a
// string, and an object with neither. Without "status" (the plant's summary.failed.json) a file
// that names an error says "failed".
void from_json(const nlohmann::json& j, NodeStatus& s);

class NodeStatusError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The status file at `path`; nullopt when there is none (the node died before writing it).
// Throws NodeStatusError naming `path` when it does not parse or is not a status.
std::optional<NodeStatus> read_node_status(const std::filesystem::path& path);

}  // namespace tdswitch::launch
