// A game of tdswitch (hallway, territory) as `tdswitch run <game>-deploy` builds it, stepped from
// Python: the same game, schedule and plant stream (stream_seed(seed, "plant")) as the episode
// driver, so that a Python loop plays the very episodes the C++ run plays.
#include <cmath>
#include <optional>

#include "binding.hpp"
#include "facl/random.hpp"

namespace tdswitch::python {
namespace {

class GameCore final {
 public:
  GameCore(const assembly::Config& config, std::optional<int> episodes)
      : config_(config),
        setup_(assembly::make_game_setup(config.game(), config, assembly::LearningPhase::kDeployment)),
        game_(*setup_.game) {
    const auto settings = deploy_settings(config);
    schedule_.emplace(assembly::make_schedule(setup_, config, setup_.deploy_schedule, episodes.value_or(settings.episodes),
                                              settings.env_change_every));
    seed(settings.seed);
    observations_.resize(static_cast<size_t>(game_.agent_count() * game_.observation_size()));
    rewards_.resize(static_cast<size_t>(game_.agent_count()));
  }

  void seed(std::uint64_t run_seed) {
    rng_ = facl::Rng(facl::stream_seed(run_seed, "plant"));
    episode_ = 0;
    override_.reset();
  }

  // The next episode's first observations (agent-major).
  Array reset() {
    ++episode_;
    environment_ = override_ ? *override_ : schedule_->at(episode_);
    changed_ = override_ ? override_changed_ : schedule_->changes_at(episode_);
    override_changed_ = false;
    game_.reset(environment_, rng_, observations_);
    over_ = false;
    steps_ = 0;
    return Array(static_cast<py::ssize_t>(observations_.size()), observations_.data());
  }

  py::tuple step(const Array& actions) {
    if (episode_ == 0) throw py::value_error("step: call reset() first");
    if (over_) throw py::value_error("step: the episode is over (it ended with '" + outcome_ + "'); call reset()");
    const auto n = static_cast<py::ssize_t>(game_.agent_count());
    if (actions.ndim() != 1 || actions.shape(0) != n)
      throw py::value_error("step: expected " + std::to_string(n) + " actions, one per agent");
    const double* a = actions.data();
    for (py::ssize_t i = 0; i < n; ++i) check_action(i, a[i]);
    const plant::StepResult r = game_.step(std::span<const double>(a, static_cast<size_t>(n)), observations_, rewards_);
    ++steps_;
    over_ = r.over();
    outcome_ = std::string(plant::outcome_name(r.outcome));
    return py::make_tuple(Array(static_cast<py::ssize_t>(observations_.size()), observations_.data()),
                          Array(n, rewards_.data()), outcome_, r.terminal);
  }

  void set_environment(const py::dict& values) {
    plant::Environment env = override_ ? *override_ : schedule_->at(std::max(episode_, 1));
    for (const auto& [k, v] : values) {
      const std::string name = py::str(k);
      const double x = v.cast<double>();
      check_parameter(name, x);
      env.set(name, x);
    }
    override_changed_ = !override_ || !(env == *override_);
    override_ = env;
  }

  py::dict environment() const {
    py::dict d;
    for (const auto& [k, v] : environment_.values()) d[py::str(k)] = v;
    return d;
  }

  py::list ranges() const {
    py::list out;
    for (const auto& r : game_.environment_ranges()) out.append(py::make_tuple(r.name, r.lo, r.hi));
    return out;
  }

  py::list observation_ranges() const {
    py::list out;
    for (const auto& p : setup_.llp_inputs) out.append(py::make_tuple(p.lo(), p.hi()));
    return out;
  }

  std::vector<int> change_episodes() const {
    std::vector<int> out;
    for (const auto& c : schedule_->changes()) out.push_back(c.episode);
    return out;
  }

  bool succeeded(int agent, const std::string& outcome) const { return game_.succeeded(agent, parse_outcome(outcome)); }

  const assembly::GameSetup& setup() const { return setup_; }
  plant::Game& game() { return game_; }
  int episode() const { return episode_; }
  bool changed() const { return changed_; }
  bool period_ends() const { return !override_ && schedule_->changes_at(episode_ + 1); }
  int steps() const { return steps_; }
  bool over() const { return over_; }

 private:
  void check_action(py::ssize_t agent, double a) const {
    const std::string who = setup_.game->agent_names()[static_cast<size_t>(agent)];
    if (!std::isfinite(a)) throw py::value_error("step: the action of '" + who + "' is " + std::to_string(a) + ", not finite");
    if (a < setup_.llp.action_min || a > setup_.llp.action_max)
      throw py::value_error("step: the action of '" + who + "' is " + std::to_string(a) + ", outside the action range [" +
                            std::to_string(setup_.llp.action_min) + ", " + std::to_string(setup_.llp.action_max) + "]");
  }
  void check_parameter(const std::string& name, double x) const {
    for (const auto& r : game_.environment_ranges())
      if (r.name == name) {
        if (!(x >= r.lo && x <= r.hi))
          throw py::value_error("environment: " + name + " = " + std::to_string(x) + " is outside [" + std::to_string(r.lo) +
                                ", " + std::to_string(r.hi) + "]");
        return;
      }
    throw py::key_error("environment: the " + config_.game() + " has no parameter '" + name + "'");
  }

  assembly::Config config_;
  assembly::GameSetup setup_;
  plant::Game& game_;
  std::optional<plant::EnvironmentSchedule> schedule_;
  facl::Rng rng_;
  int episode_ = 0, steps_ = 0;
  bool over_ = false, changed_ = false, override_changed_ = false;
  std::string outcome_ = "running";
  plant::Environment environment_;
  std::optional<plant::Environment> override_;
  std::vector<double> observations_, rewards_;
};

}  // namespace

msg::StepStatus parse_status(const std::string& name) {
  if (name == "first") return msg::StepStatus::kFirst;
  if (name == "running") return msg::StepStatus::kRunning;
  if (name == "terminal") return msg::StepStatus::kTerminal;
  if (name == "timeout") return msg::StepStatus::kTimeout;
  throw py::value_error("step status '" + name + "': one of first, running, terminal, timeout");
}

plant::Outcome parse_outcome(const std::string& name) {
  for (auto o : {plant::Outcome::kRunning, plant::Outcome::kSuccess, plant::Outcome::kAlone, plant::Outcome::kTimeout,
                 plant::Outcome::kInvaderWin, plant::Outcome::kDefenderWin, plant::Outcome::kFailure})
    if (plant::outcome_name(o) == name) return o;
  throw py::value_error("outcome '" + name + "': one of running, success, alone, timeout, invader_win, defender_win, failure");
}

void bind_game(py::module_& m) {
  py::class_<GameCore>(m, "GameCore", "a game as the episode driver plays it (use tdswitch.ParallelEnv)")
      .def(py::init<const assembly::Config&, std::optional<int>>(), py::arg("config"), py::arg("episodes") = py::none())
      .def("seed", &GameCore::seed)
      .def("reset", &GameCore::reset)
      .def("step", &GameCore::step)
      .def("set_environment", &GameCore::set_environment)
      .def("environment", &GameCore::environment)
      .def("environment_ranges", &GameCore::ranges)
      .def("observation_ranges", &GameCore::observation_ranges)
      .def("succeeded", &GameCore::succeeded)
      .def_property_readonly("agent_names", [](const GameCore& g) { return g.setup().game->agent_names(); })
      .def_property_readonly("observation_size", [](const GameCore& g) { return g.setup().game->observation_size(); })
      .def_property_readonly("max_steps", [](const GameCore& g) { return g.setup().game->max_steps(); })
      .def_property_readonly("action_min", [](const GameCore& g) { return g.setup().llp.action_min; })
      .def_property_readonly("action_max", [](const GameCore& g) { return g.setup().llp.action_max; })
      .def_property_readonly("environment_names", [](const GameCore& g) { return g.setup().env_names(); })
      .def_property_readonly("change_episodes", &GameCore::change_episodes)
      .def_property_readonly("episode", &GameCore::episode)
      .def_property_readonly("changed", &GameCore::changed)
      .def_property_readonly("period_ends", &GameCore::period_ends)
      .def_property_readonly("steps", &GameCore::steps)
      .def_property_readonly("over", &GameCore::over);
}

}  // namespace tdswitch::python
