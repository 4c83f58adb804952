#pragma once
// The command-line layer of all six executables (tdswitch, tdswitch-launch, -plant, -controller,
// -switch, -monitor): the options they share, the config assembly, and run_tool, the one place
// that turns what went wrong into an exit code (docs/architecture.md, "Exit codes"):
//
//   0    done
//   1    a runtime failure: a peer missing at start-up or lost mid-run, a timeout, an I/O error
//   2    bad input, refused before anything runs: flags, values, config keys, policy files
//   130  stopped by SIGINT or SIGTERM
#include <CLI/CLI.hpp>

#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "assembly/config.hpp"
#include "facl/interrupted.hpp"

namespace tdswitch::assembly {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitSignal = 130;


// --config FILE --set key=value --seed N --episodes N, as every tool that runs an experiment takes
// them (the `evaluate` subcommand has its own: --episodes there means deploy episodes per run).
struct ConfigOptions {
  std::string config_file;
  std::vector<std::string> sets;
  std::optional<std::int64_t> seed;
  std::optional<std::int64_t> episodes;

  void add_to(CLI::App& cli, const std::string& episodes_help);
  // The embedded defaults of the experiment's game, then --config, the --set in order, --seed and
  // --episodes (into the experiment's episodes key). Throws std::invalid_argument for an unknown
  // experiment, ConfigError for a bad key or value.
  Config assemble(const std::string& experiment) const;
};

// "<tool>: error: <message>" on stderr, one line.
void print_error(const char* tool, const std::string& message);

// "<tool> <version> (commit <sha>)": what --version prints (assembly/source_commit.hpp).
std::string version_line(const char* tool);

// Parses argv into `cli`, then runs `body`, whose result is the exit code. CLI11's errors and a
// std::invalid_argument, ConfigError or facl::PolicyFileError from the body exit 2; facl::Interrupted
// (a signal ended it) 130; any other exception 1. --help and --version (version_line) print and exit 0.
int run_tool(const char* tool, CLI::App& cli, int argc, char** argv, const std::function<int()>& body);

}  // namespace tdswitch::assembly
