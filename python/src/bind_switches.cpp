// Every switch mode as a Python object: built by the binding's factory (switch_factory) and called
// through the in-process switch port, exactly as the episode driver calls it after each episode.
#include "binding.hpp"
#include "experiments/in_process_ports.hpp"
#include "switch_factory.hpp"

namespace tdswitch::python {
namespace {

class SwitchSet final {
 public:
  SwitchSet(const assembly::Config& config, std::uint64_t seed, const std::optional<std::string>& hlp,
            const std::optional<experiments::LlpCalibration>& calibration)
      : setup_(assembly::make_game_setup(config.game(), config, assembly::LearningPhase::kDeployment)),
        agents_(setup_.game->agent_count()),
        built_(build_switches(config, setup_, seed, hlp, calibration)),
        units_(built_.units),
        port_(std::move(built_.policies), agents_, built_.combine) {}

  py::list first_decisions() {
    std::vector<plant::SwitchDecision> next(static_cast<size_t>(agents_));
    port_.first_decisions(next);
    return decisions(next, std::vector<double>(next.size(), 0.0));
  }

  py::list decide(int episode, const std::vector<facl::TdSummary>& td, const std::vector<bool>& learning,
                  const std::vector<bool>& success, const std::string& outcome, int steps, bool period_ends) {
    const auto n = static_cast<size_t>(agents_);
    if (td.size() != n || learning.size() != n || success.size() != n)
      throw py::value_error("switch: one TD summary, learning flag and success per agent (" + std::to_string(n) + ")");
    std::vector<std::uint8_t> on(learning.begin(), learning.end());
    std::vector<msg::AgentResult> results(n);
    for (size_t a = 0; a < n; ++a) results[a].success = success[a];
    const std::string name(plant::outcome_name(parse_outcome(outcome)));
    std::vector<double> rewards(n);
    std::vector<plant::SwitchDecision> next(n);
    port_.decide({episode, td, on, results, name.c_str(), steps, period_ends}, rewards, next);
    return decisions(next, rewards);
  }

  const std::vector<std::string>& units() const { return units_; }

 private:
  static py::list decisions(const std::vector<plant::SwitchDecision>& next, const std::vector<double>& rewards) {
    py::list out;
    for (size_t a = 0; a < next.size(); ++a) out.append(py::make_tuple(next[a].learning_on, next[a].output, rewards[a]));
    return out;
  }

  assembly::GameSetup setup_;
  int agents_;
  BuiltSwitches built_;
  std::vector<std::string> units_;
  experiments::InProcessSwitches port_;
};

}  // namespace

void bind_switches(py::module_& m) {
  py::class_<SwitchSet>(m, "SwitchSet", "the switches of a deployed run (use tdswitch.Switch)")
      .def(py::init<const assembly::Config&, std::uint64_t, const std::optional<std::string>&,
                    const std::optional<experiments::LlpCalibration>&>(),
           py::arg("config"), py::arg("seed"), py::arg("hlp") = py::none(), py::arg("calibration") = py::none())
      .def_property_readonly("units", &SwitchSet::units)
      .def("first_decisions", &SwitchSet::first_decisions)
      .def("decide", &SwitchSet::decide);
  m.def("needs_calibration", &needs_calibration);
}

}  // namespace tdswitch::python
