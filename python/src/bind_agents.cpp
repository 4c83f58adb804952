// The deployed LLP (controllers/llp_agent, built as `tdswitch run <game>-deploy` builds it): load
// and save .tdp files, one observe() per step (TD, learning when on, next action), the episode's TD
// statistics; the calibration a deployed switch needs; and the episodes.csv writer of the runs.
#include <cmath>
#include <deque>

#include "assembly/components.hpp"
#include "binding.hpp"
#include "experiments/calibration.hpp"
#include "experiments/run_output.hpp"
#include "facl/policy_file.hpp"
#include "plant/episode_driver.hpp"
#include "switch/change_detectors.hpp"

namespace tdswitch::python {

LlpTeam::LlpTeam(const assembly::Config& config, std::uint64_t seed)
    : config_(config),
      setup_(assembly::make_game_setup(config.game(), config, assembly::LearningPhase::kDeployment)),
      names_(setup_.game->agent_names()),
      observation_size_(setup_.game->observation_size()),
      agents_(assembly::make_agents(setup_, names_, seed)) {}

int LlpTeam::index(const std::string& name) const {
  for (size_t a = 0; a < names_.size(); ++a)
    if (names_[a] == name) return static_cast<int>(a);
  std::string known;
  for (const auto& n : names_) known += (known.empty() ? "" : ", ") + n;
  throw py::key_error("no agent '" + name + "' in the " + config_.game() + " (its agents: " + known + ")");
}

void LlpTeam::load(const std::string& path) { assembly::load_llp(agents_, names_, path, setup_.llp_kind()); }
void LlpTeam::save(const std::string& path) const {
  facl::write_policy_file(path, assembly::llp_file(agents_, names_, setup_.llp_kind()));
}

namespace {

double observe(LlpTeam& team, const std::string& name, const Array& observation, double reward, const std::string& status) {
  const int a = team.index(name);
  if (observation.ndim() != 1 || observation.shape(0) != team.observation_size())
    throw py::value_error("observe: the observation of '" + name + "' must be " + std::to_string(team.observation_size()) +
                          " numbers");
  const msg::StepStatus s = parse_status(status);
  if (s != msg::StepStatus::kFirst && !std::isfinite(reward))
    throw py::value_error("observe: the reward of '" + name + "' is not finite");
  for (py::ssize_t i = 0; i < observation.shape(0); ++i)
    if (!std::isfinite(observation.data()[i])) throw py::value_error("observe: the observation of '" + name + "' is not finite");
  return team.agents()[static_cast<size_t>(a)].observe(
      std::span<const double>(observation.data(), static_cast<size_t>(observation.shape(0))), reward, s);
}

// The batched form: every agent's observe() in one call, (agents, size) observations -> actions.
Array observe_all(LlpTeam& team, const Array& observations, const Array& rewards, const std::string& status) {
  const auto n = static_cast<py::ssize_t>(team.names().size());
  const auto size = static_cast<py::ssize_t>(team.observation_size());
  if (observations.size() != n * size)
    throw py::value_error("observe_all: observations must be (" + std::to_string(n) + ", " + std::to_string(size) + ")");
  if (rewards.ndim() != 1 || rewards.shape(0) != n) throw py::value_error("observe_all: one reward per agent");
  const msg::StepStatus s = parse_status(status);
  Array actions(n);
  for (py::ssize_t a = 0; a < n; ++a) {
    const std::span<const double> obs(observations.data() + a * size, static_cast<size_t>(size));
    for (double x : obs)
      if (!std::isfinite(x)) throw py::value_error("observe_all: the observation of '" + team.names()[a] + "' is not finite");
    actions.mutable_data()[a] = team.agents()[static_cast<size_t>(a)].observe(obs, rewards.data()[a], s);
  }
  return actions;
}

// What a run writes of each episode, per agent, with the driver's success window (kSuccessWindow).
class EpisodeLog final {
 public:
  EpisodeLog(const std::string& path, std::vector<std::string> agents, std::vector<std::string> environment)
      : csv_(path, agents, environment), names_(environment), windows_(agents.size()), counts_(agents.size(), 0),
        records_(agents.size()) {}

  void write(int episode, const std::vector<bool>& learning, const std::vector<facl::TdSummary>& td,
             const std::vector<double>& returns, int steps, const std::string& outcome, const std::vector<bool>& success,
             const py::dict& environment, const std::vector<double>& hlp_output, const std::vector<double>& hlp_reward) {
    const size_t n = records_.size();
    for (const size_t size : {learning.size(), td.size(), returns.size(), success.size()})
      if (size != n) throw py::value_error("EpisodeLog.write: one value per agent (" + std::to_string(n) + ")");
    if (hlp_output.size() != n || hlp_reward.size() != n) throw py::value_error("EpisodeLog.write: one switch value per agent");
    std::vector<std::pair<std::string, double>> values;
    for (const auto& name : names_) values.emplace_back(name, environment[py::str(name)].cast<double>());
    environment_ = plant::Environment(values);
    for (size_t a = 0; a < n; ++a) {
      auto& window = windows_[a];
      window.push_back(success[a] ? 1 : 0);
      counts_[a] += success[a] ? 1 : 0;
      if (static_cast<int>(window.size()) > plant::kSuccessWindow) {
        counts_[a] -= window.front();
        window.pop_front();
      }
      plant::EpisodeRecord& r = records_[a];
      r = {episode, static_cast<int>(a), learning[a], td[a], returns[a], steps, parse_outcome(outcome), success[a],
           static_cast<double>(counts_[a]) / static_cast<double>(window.size()), &environment_, hlp_output[a], hlp_reward[a]};
    }
    csv_.write(records_);
  }

 private:
  experiments::EpisodeCsv csv_;
  std::vector<std::string> names_;
  std::vector<std::deque<std::uint8_t>> windows_;
  std::vector<int> counts_;
  std::vector<plant::EpisodeRecord> records_;
  plant::Environment environment_;
};

void bind_td_summary(py::module_& m) {
  py::class_<facl::TdSummary>(m, "TdSummary", "an episode's TD statistics: mean, std, count")
      .def(py::init([](double mean, double std, std::int64_t count) { return facl::TdSummary{mean, std, count}; }),
           py::arg("mean") = 0.0, py::arg("std") = 0.0, py::arg("count") = 0)
      .def_readwrite("mean", &facl::TdSummary::mean)
      .def_readwrite("std", &facl::TdSummary::std)
      .def_readwrite("count", &facl::TdSummary::count)
      .def("__repr__", [](const facl::TdSummary& t) {
        return "TdSummary(mean=" + std::to_string(t.mean) + ", std=" + std::to_string(t.std) + ", count=" +
               std::to_string(t.count) + ")";
      });
}

// A user's agent calibrated as calibrate_llp calibrates the LLP: from its TD statistics in greedy and
// in learning episodes of the nominal environment, and its greedy success.
experiments::LlpCalibration calibration_from(const std::vector<facl::TdSummary>& greedy,
                                             const std::vector<facl::TdSummary>& learning, double greedy_success) {
  if (greedy.size() < 2 || learning.size() < 2) throw py::value_error("calibration_from: at least 2 episodes of each");
  if (!(greedy_success >= 0 && greedy_success <= 1)) throw py::value_error("calibration_from: greedy_success in [0, 1]");
  experiments::LlpCalibration c;
  c.episodes = static_cast<int>(greedy.size());
  std::vector<double> stds;
  for (const auto& t : greedy) stds.push_back(t.std);
  c.median_td_std = learning_switch::median_of(stds);
  if (!(c.median_td_std > 0)) throw py::value_error("calibration_from: the median TD std is 0; cannot scale the switch");
  c.off = learning_switch::calibrate_td(greedy);
  c.on = learning_switch::calibrate_td(learning);
  c.greedy_success = greedy_success;
  return c;
}

}  // namespace

void bind_agents(py::module_& m) {
  bind_td_summary(m);
  py::class_<LlpTeam>(m, "LlpTeam", "the LLP agents of a game (use tdswitch.LLP)")
      .def(py::init<const assembly::Config&, std::uint64_t>())
      .def_property_readonly("names", &LlpTeam::names)
      .def_property_readonly("observation_size", &LlpTeam::observation_size)
      .def_property_readonly("kind", [](const LlpTeam& t) { return t.setup().llp_kind(); })
      .def_property_readonly("rule_count", [](LlpTeam& t) { return t.agents()[0].policy().actor().size(); })
      .def("load", &LlpTeam::load)
      .def("save", &LlpTeam::save)
      .def("start_episode", [](LlpTeam& t, const std::string& n, bool learning) {
        t.agents()[static_cast<size_t>(t.index(n))].start_episode(learning);
      })
      .def("observe", &observe)
      .def("observe_all", &observe_all)
      .def("td_summary", [](LlpTeam& t, const std::string& n) { return t.agents()[static_cast<size_t>(t.index(n))].td_summary(); })
      .def("last_td", [](LlpTeam& t, const std::string& n) { return t.agents()[static_cast<size_t>(t.index(n))].last_td(); })
      .def("learning", [](LlpTeam& t, const std::string& n) { return t.agents()[static_cast<size_t>(t.index(n))].learning(); });
  py::class_<experiments::LlpCalibration>(m, "Calibration", "the LLP's TD statistics in its nominal environment")
      .def_readonly("episodes", &experiments::LlpCalibration::episodes)
      .def_readonly("median_td_std", &experiments::LlpCalibration::median_td_std)
      .def_readonly("greedy_success", &experiments::LlpCalibration::greedy_success);
  m.def("calibration_from", &calibration_from, py::arg("greedy"), py::arg("learning"), py::arg("greedy_success"));
  m.def("calibrate", [](LlpTeam& team) { return experiments::calibrate_llp(team.setup(), team.agents(), team.config()); },
        py::call_guard<py::gil_scoped_release>());
  py::class_<EpisodeLog>(m, "EpisodeLog", "episodes.csv as the runs write it")
      .def(py::init<const std::string&, std::vector<std::string>, std::vector<std::string>>())
      .def("write", &EpisodeLog::write);
}

}  // namespace tdswitch::python
