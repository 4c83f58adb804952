#pragma once
// A node's life in its main: configure, run, and its status in OUT/nodes/<role>.json
// (failed / interrupted / complete) whichever way run() ends. kExitSignal when a signal ended it,
// nullopt when it completed (the caller then saves what it learned).
#include <cstdio>
#include <optional>

#include "assembly/cli.hpp"
#include "controllers/llp_agent.hpp"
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

// A controller's last word on its LLP's learning spans, when the span review is on.
inline void print_span_review(const char* tool, const controllers::LlpAgent& agent) {
  if (const auto& r = agent.review(); r.enabled())
    std::fprintf(stderr, "%s: learning spans reviewed: %lld kept, %lld undone\n", tool, static_cast<long long>(r.kept()),
                 static_cast<long long>(r.undone()));
}

}  // namespace tdswitch::bin
