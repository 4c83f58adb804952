#include "user_game.hpp"

#include <cmath>

namespace tdswitch::python {
namespace {

std::string class_name(const py::object& o) { return py::str(py::type::of(o).attr("__name__")); }

class PythonGame final : public plant::Game {
 public:
  PythonGame(py::object game, std::vector<std::string> names, int size, int max_steps,
             std::vector<plant::ParameterRange> ranges)
      : game_(std::move(game)), class_(class_name(game_)), names_(std::move(names)), size_(size),
        max_steps_(max_steps), ranges_(std::move(ranges)), success_(names_.size(), false) {}
  ~PythonGame() override {
    py::gil_scoped_acquire gil;
    game_ = py::object();
  }

  const std::vector<std::string>& agent_names() const override { return names_; }
  int observation_size() const override { return size_; }
  int max_steps() const override { return max_steps_; }
  std::vector<plant::ParameterRange> environment_ranges() const override { return ranges_; }

  void reset(const plant::Environment& env, facl::Rng& rng, std::span<double> observations) override {
    const std::uint64_t seed = rng() >> 1;  // the plant's stream; a Python int of 63 bits
    py::gil_scoped_acquire gil;
    py::dict parameters;
    for (const auto& [k, v] : env.values()) parameters[py::str(k)] = v;
    steps_ = 0;
    copy_observations(game_.attr("reset")(parameters, seed), observations, "reset");
  }

  plant::StepResult step(std::span<const double> actions, std::span<double> observations,
                         std::span<double> rewards) override {
    py::gil_scoped_acquire gil;
    Array a(static_cast<py::ssize_t>(actions.size()));
    std::copy(actions.begin(), actions.end(), a.mutable_data());
    const py::object got = game_.attr("step")(a);
    const std::string what = class_ + ".step";
    if (!py::isinstance<py::tuple>(got) || py::len(got) != 3)
      throw py::value_error(what + " returned " + std::string(py::repr(got)) +
                            "; it returns (observations, rewards, done)");
    const auto t = got.cast<py::tuple>();
    copy_observations(t[0], observations, "step");
    copy_finite(t[1], rewards, what, "rewards");
    const bool done = t[2].cast<bool>();
    ++steps_;
    if (!done && steps_ < max_steps_) return {};
    bool all = true;
    for (size_t i = 0; i < names_.size(); ++i) {
      success_[i] = game_.attr("success")(names_[i]).cast<bool>();
      all = all && success_[i];
    }
    if (!done) return {plant::Outcome::kTimeout, false};
    return {all ? plant::Outcome::kSuccess : plant::Outcome::kFailure, true};
  }

  bool succeeded(int agent, plant::Outcome) const override { return success_[agent]; }

 private:
  void copy_observations(const py::handle& got, std::span<double> out, const char* method) const {
    copy_finite(got, out, class_ + "." + method, "an observation");
  }
  // `got` must hold out.size() finite numbers (any shape of that size: (agents, size) or flat).
  void copy_finite(const py::handle& got, std::span<double> out, const std::string& what, const char* name) const {
    Array a;
    try {
      a = Array::ensure(got);
    } catch (const py::error_already_set&) {
      a = Array();
    }
    if (!a) throw py::type_error(what + " returned " + name + " that is no array of numbers: " + std::string(py::repr(got)));
    const auto n = static_cast<size_t>(a.size());
    if (n != out.size()) {
      std::string shape = "(";
      for (py::ssize_t d = 0; d < a.ndim(); ++d) shape += (d ? ", " : "") + std::to_string(a.shape(d));
      throw py::value_error(what + " returned " + name + " of shape " + shape + (a.ndim() == 1 ? ",)" : ")") + ", " +
                            std::to_string(n) + " numbers; the game has " + std::to_string(names_.size()) +
                            " agent(s) x " + std::to_string(out.size() / names_.size()) +
                            (std::string(name) == "rewards" ? " reward(s)" : " observation(s) (observation_ranges())"));
    }
    const double* p = a.data();
    for (size_t i = 0; i < n; ++i) {
      if (!std::isfinite(p[i]))
        throw py::value_error(what + " returned " + name + " with " + std::to_string(p[i]) + " at index " +
                              std::to_string(i) + " (agent " + names_[i * names_.size() / n] + "): not finite");
      out[i] = p[i];
    }
  }

  py::object game_;
  std::string class_;
  std::vector<std::string> names_;
  int size_;
  int max_steps_;
  std::vector<plant::ParameterRange> ranges_;
  int steps_ = 0;
  std::vector<bool> success_;
};

py::object method(const py::object& game, const char* name, const std::string& cls) {
  if (!py::hasattr(game, name) || !PyCallable_Check(game.attr(name).ptr()))
    throw py::type_error("game " + cls + " has no method " + name + "()");
  return game.attr(name)();
}

}  // namespace

assembly::OwnGame own_game(const py::object& game) {
  const std::string cls = class_name(game);
  for (const char* m : {"reset", "step", "success"})
    if (!py::hasattr(game, m)) throw py::type_error("game " + cls + " has no method " + m + "()");
  assembly::OwnGame own;
  own.name = py::hasattr(game, "name") ? py::str(game.attr("name")).cast<std::string>() : cls;
  auto names = method(game, "agent_names", cls).cast<std::vector<std::string>>();
  if (names.empty()) throw py::value_error(cls + ".agent_names() is empty");
  for (const auto& r : method(game, "observation_ranges", cls).cast<std::vector<std::pair<double, double>>>())
    own.observation_ranges.push_back(r);
  own.action_max = method(game, "action_bound", cls).cast<double>();
  const int max_steps = method(game, "max_steps", cls).cast<int>();
  if (max_steps < 1) throw py::value_error(cls + ".max_steps() is " + std::to_string(max_steps) + "; at least 1");
  std::vector<std::pair<std::string, double>> nominal;
  for (const auto& [k, v] : method(game, "environment", cls).cast<std::map<std::string, std::tuple<double, double, double>>>()) {
    const auto [value, lo, hi] = v;
    if (!(lo <= value && value <= hi))
      throw py::value_error(cls + ".environment(): '" + k + "' nominal " + std::to_string(value) + " outside [" +
                            std::to_string(lo) + ", " + std::to_string(hi) + "]");
    nominal.emplace_back(k, value);
    own.random_ranges.push_back({k, lo, hi});
  }
  own.nominal = plant::Environment(nominal);
  if (py::hasattr(game, "changes"))
    for (const auto& [episode, set] : game.attr("changes")().cast<std::vector<std::pair<int, std::map<std::string, double>>>>()) {
      plant::EnvChange change{episode, {}};
      for (const auto& [k, v] : set) {
        own.nominal.get(k);  // std::out_of_range (KeyError) naming an unknown parameter
        change.set.emplace_back(k, v);
      }
      own.deploy_changes.push_back(std::move(change));
    }
  if (py::hasattr(game, "fuzzy_sets")) own.mfs = game.attr("fuzzy_sets").cast<int>();
  const int size = static_cast<int>(own.observation_ranges.size());
  own.game = std::make_unique<PythonGame>(game, std::move(names), size, max_steps, own.random_ranges);
  return own;
}

}  // namespace tdswitch::python
