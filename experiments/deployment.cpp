#include "experiments/deployment.hpp"

#include <memory>

#include "assembly/components.hpp"
#include "experiments/calibration.hpp"
#include "experiments/experiment_switches.hpp"
#include "experiments/in_process_ports.hpp"
#include "experiments/main_run.hpp"
#include "experiments/prerequisites.hpp"
#include "facl/policy_file.hpp"
#include "switch/change_detectors.hpp"

namespace tdswitch::app {

namespace fs = std::filesystem;
using learning_switch::LearningSwitch;
using learning_switch::SwitchParams;

void deploy(const ExperimentContext& x, RunSummary& summary) {
  if (x.request.remote_agents && x.request.remote_switches) {
    const auto schedule = x.main_schedule();
    play_main(x, nullptr, *x.request.remote_agents, *x.request.remote_switches, schedule, summary);
    return;
  }
  const fs::path llp = given_or_pretrained_llp(x, summary);
  auto agents = make_agents(x.setup, x.names, x.seed);
  load_llp(agents, x.names, llp, x.setup.llp_kind());
  InProcessAgents agent_port(agents, x.game.observation_size());
  SwitchParams params = switch_params_from(x.config);
  const std::string& mode = x.config.choice("switch.mode");
  std::vector<std::unique_ptr<LearningSwitch>> hlps;
  if (mode == "learned") {
    hlps = load_hlp(given_or_trained_hlp(x, summary, llp), switch_units(x.config, x.names), params, x.seed, false, x.setup.hlp_kind());
  }
  // The threshold baseline's absolute level; the detectors calibrate on the LLP.
  const SwitchScales scales = learning_switch::is_detector_mode(mode) || mode == "success-threshold"
                                  ? switch_scales(x, agents, params, summary)
                                  : SwitchScales{0, 0, x.settings.switch_.threshold};
  std::vector<LearningSwitch*> learned;
  InProcessSwitches switches = make_switches(x, mode, std::move(hlps), params, scales, learned);
  const auto schedule = x.main_schedule();
  MainRunSteps steps;
  steps.save = [&](facl::Checkpoint& c) {
    facl::StateWriter w;
    switches.save_state(w);
    c.add("switches", w.bytes());
  };
  steps.load = [&](const facl::Checkpoint& c, const std::string& source) {
    facl::StateReader r(c.section("switches", source), source + " (switches)");
    switches.load_state(r);
    r.expect_end();
  };
  play_main(x, &agents, agent_port, switches, schedule, summary, steps);
  if (!learned.empty())
    facl::write_policy_file(x.request.out / "policies" / "hlp.tdp",
                            hlp_file(learned, switch_units(x.config, x.names), params, x.setup.hlp_kind()));
}

}  // namespace tdswitch::app
