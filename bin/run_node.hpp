#pragma once
// A node's life in its main: configure, run, and its status in OUT/nodes/<role>.json
// (failed / interrupted / complete) whichever way run() ends. kExitSignal when a signal ended it,
// nullopt when it completed (the caller then saves what it learned).
#include <optional>

#include "app/cli.hpp"
#include "deploy/node_result.hpp"

namespace tdswitch::bin {

template <class Node, class Summary>
std::optional<int> run_node(Node& node, const Summary& summary) {
  if (node.configure() == deploy::NodeResult::kInterrupted) return app::kExitSignal;
  deploy::NodeResult result;
  try {
    result = node.run();
  } catch (...) {
    summary("failed");
    throw;
  }
  if (result == deploy::NodeResult::kInterrupted) {
    summary("interrupted");
    return app::kExitSignal;
  }
  node.shutdown();
  summary("complete");
  return std::nullopt;
}

}  // namespace tdswitch::bin
