#pragma once
// How a node's configure() or run() ended, when it did not throw: the executable turns
// kInterrupted into exit code 130 (assembly/cli.hpp).
#include <cstdint>

namespace tdswitch::deploy {

enum class NodeResult : std::uint8_t {
  kDone,
  kInterrupted,  // SIGINT or SIGTERM
};

}  // namespace tdswitch::deploy
