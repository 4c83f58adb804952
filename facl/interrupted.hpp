#pragma once
// The one exception for "a stop was requested" (SIGINT or SIGTERM): an in-process run that stops
// between two episodes, a deployed port whose wait the shutdown ended, a tool's body. assembly::run_tool
// turns it into exit code 130. It lives in facl/, the floor every folder that can be stopped may
// include (deploy/, assembly/, experiments/, studies/, launch/; docs/architecture.md).
#include <stdexcept>

namespace tdswitch::facl {

class Interrupted final : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace tdswitch::facl
