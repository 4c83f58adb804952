#pragma once
// The pybind11 module tdswitch._core (docs/python.md): one bind_* function per concept, each in
// its own file; the Python package (python/tdswitch/) puts the dict/numpy conventions on top.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "assembly/config.hpp"
#include "assembly/game_setup.hpp"
#include "assembly/settings.hpp"
#include "controllers/llp_agent.hpp"
#include "facl/td_stats.hpp"
#include "messages/driver_messages.hpp"
#include "plant/game.hpp"

namespace tdswitch::python {

namespace py = pybind11;
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

void bind_config(py::module_& m);
void bind_game(py::module_& m);
void bind_agents(py::module_& m);
void bind_switches(py::module_& m);
void bind_runs(py::module_& m);

// The deploy settings of `config` (the schedule length, change cadence, switch settings).
assembly::ExperimentSettings deploy_settings(const assembly::Config& config);
// "first", "running", "terminal", "timeout"; throws ValueError naming the others.
msg::StepStatus parse_status(const std::string& name);
plant::Outcome parse_outcome(const std::string& name);

// The LLP agents of a game, as `tdswitch run` builds them deployed (make_agents: "llp/<name>").
class LlpTeam final {
 public:
  LlpTeam(const assembly::Config& config, std::uint64_t seed);
  const std::vector<std::string>& names() const { return names_; }
  int index(const std::string& name) const;  // KeyError naming the agents
  void load(const std::string& path);
  void save(const std::string& path) const;
  std::vector<controllers::LlpAgent>& agents() { return agents_; }
  const assembly::GameSetup& setup() const { return setup_; }
  const assembly::Config& config() const { return config_; }
  int observation_size() const { return observation_size_; }

 private:
  assembly::Config config_;
  assembly::GameSetup setup_;
  std::vector<std::string> names_;
  int observation_size_;
  std::vector<controllers::LlpAgent> agents_;
};

}  // namespace tdswitch::python
