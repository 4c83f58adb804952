// Runs from Python on the code path of `tdswitch run` and `tdswitch evaluate` (run_experiment,
// run_evaluation), with the GIL released and the same progress on stderr. A Ctrl-C stops the run
// between episodes as it stops `tdswitch run` (KeyboardInterrupt). A user's switch (a Python
// object) replaces the built-in one through the deployed run's ports.
#include <atomic>
#include <chrono>
#include <csignal>
#include <optional>
#include <stop_token>
#include <thread>

#include "assembly/components.hpp"
#include "binding.hpp"
#include "experiments/experiments.hpp"
#include "experiments/in_process_ports.hpp"
#include "studies/evaluation.hpp"
#include "user_game.hpp"

namespace tdswitch::python {
namespace {

// SIGINT/SIGTERM stop the run while it is in C++ (Python's own handler would only note it for when
// the run returns). The handler may only store a lock-free flag; a watcher thread turns the flag into
// the run's stop request (RunRequest::stop), which std::stop_source::request_stop is not safe to be
// in a handler. (python/ may not include runtime/, whose StopSignal does the same for the mains.)
class StopOnSignal final {
 public:
  StopOnSignal() {
    signalled() = 0;
    struct sigaction sa {};
    sa.sa_handler = [](int sig) { signalled() = sig; };
    sigemptyset(&sa.sa_mask);
    ::sigaction(SIGINT, &sa, &old_int_);
    ::sigaction(SIGTERM, &sa, &old_term_);
    watcher_ = std::jthread([this](std::stop_token done) {
      while (!done.stop_requested()) {
        if (signalled() != 0) {
          source_.request_stop();
          return;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    });
  }
  ~StopOnSignal() {
    watcher_ = {};  // requests the watcher's end and joins it
    ::sigaction(SIGINT, &old_int_, nullptr);
    ::sigaction(SIGTERM, &old_term_, nullptr);
  }
  std::stop_token token() const { return source_.get_token(); }

 private:
  static std::atomic<int>& signalled() {
    static std::atomic<int> sig{0};
    return sig;
  }
  struct sigaction old_int_ {}, old_term_ {};
  std::stop_source source_;
  std::jthread watcher_;
};

// The switch port over a Python object with first_decisions() and decide(episode, td, learning,
// success, outcome, steps, period_ends), each giving one (learning_on, output, reward) per agent.
class PythonSwitchPort final : public plant::SwitchPort {
 public:
  explicit PythonSwitchPort(py::object policy) : policy_(std::move(policy)) {}
  void first_decisions(std::span<plant::SwitchDecision> next) override {
    py::gil_scoped_acquire gil;
    std::vector<double> rewards(next.size());
    take(policy_.attr("first_decisions")(), next, rewards, "first_decisions");
  }
  void decide(const plant::SwitchInput& in, std::span<double> rewards, std::span<plant::SwitchDecision> next) override {
    py::gil_scoped_acquire gil;
    std::vector<bool> learning(in.learning.begin(), in.learning.end()), success;
    for (const auto& r : in.results) success.push_back(r.success);
    const std::vector<facl::TdSummary> td(in.td.begin(), in.td.end());
    take(policy_.attr("decide")(in.episode, td, learning, success, std::string(in.outcome), in.steps, in.period_ends), next,
         rewards, "decide");
  }

 private:
  static void take(const py::object& got, std::span<plant::SwitchDecision> next, std::span<double> rewards, const char* what) {
    const auto list = got.cast<std::vector<py::tuple>>();
    if (list.size() != next.size())
      throw py::value_error(std::string("switch.") + what + " gave " + std::to_string(list.size()) + " decisions for " +
                            std::to_string(next.size()) + " agents");
    for (size_t a = 0; a < next.size(); ++a) {
      next[a] = {list[a][0].cast<bool>(), list[a][1].cast<double>()};
      rewards[a] = list[a][2].cast<double>();
    }
  }
  py::object policy_;
};

void run(const std::string& experiment, const std::string& out, const assembly::Config& config,
         const std::optional<std::string>& llp, const std::optional<std::string>& hlp, bool quiet, bool force, bool plot,
         const py::object& user_switch, const py::object& user_game) {
  experiments::RunRequest request;
  request.experiment = experiment;
  request.out = out;
  request.config = config;
  if (llp) request.llp = *llp;
  if (hlp) request.hlp = *hlp;
  request.quiet = quiet;
  request.force = force;
  request.plot = plot;
  request.claim_output = true;
  request.checkpoint_role = "run";
  if (!user_game.is_none()) {  // a user's game in place of the experiment's (called with the GIL released)
    request.game_setup = [&user_game](const assembly::Config& c, assembly::LearningPhase phase) {
      py::gil_scoped_acquire gil;
      return assembly::own_game_setup(own_game(user_game), c, phase);
    };
  }
  std::optional<assembly::GameSetup> setup;
  std::vector<controllers::LlpAgent> agents;
  std::optional<experiments::InProcessAgents> agent_port;
  std::optional<PythonSwitchPort> switch_port;
  if (!user_switch.is_none()) {  // the agents as the run builds them, the user's switch over them
    if (!llp) throw py::value_error("run: a user's switch needs llp=PATH (the agents it switches)");
    const auto phase = assembly::LearningPhase::kDeployment;
    setup.emplace(request.game_setup ? request.game_setup(config, phase) : assembly::make_game_setup(config.game(), config, phase));
    const auto names = setup->game->agent_names();
    agents = assembly::make_agents(*setup, names, deploy_settings(config).seed);
    assembly::load_llp(agents, names, *llp, setup->llp_kind());
    agent_port.emplace(agents, setup->game->observation_size());
    switch_port.emplace(user_switch);
    request.remote_agents = &*agent_port;
    request.remote_switches = &*switch_port;
  }
  StopOnSignal stop;
  request.stop = stop.token();
  py::gil_scoped_release release;
  experiments::run_experiment(request);
}

void evaluate(const std::string& out, const assembly::Config& config, const std::string& llp,
              const std::vector<std::string>& hlps, const std::vector<std::int64_t>& seeds,
              const std::vector<std::string>& modes, int jobs, bool quiet) {
  studies::EvaluationRequest request{out, config, llp, {}, seeds, modes, jobs, quiet};
  for (const auto& h : hlps) request.hlps.emplace_back(h);
  StopOnSignal stop;
  request.stop = stop.token();
  py::gil_scoped_release release;
  studies::run_evaluation(request);
}

}  // namespace

void bind_runs(py::module_& m) {
  m.def("run", &run, py::arg("experiment"), py::arg("out"), py::arg("config"), py::arg("llp") = py::none(),
        py::arg("hlp") = py::none(), py::arg("quiet") = false, py::arg("force") = false, py::arg("plot") = false,
        py::arg("switch") = py::none(), py::arg("game") = py::none());
  m.def("evaluate", &evaluate, py::arg("out"), py::arg("config"), py::arg("llp"), py::arg("hlps"), py::arg("seeds"),
        py::arg("modes"), py::arg("jobs") = 2, py::arg("quiet") = false);
}

}  // namespace tdswitch::python
