#include "experiments/deployment.hpp"

#include <memory>

#include "assembly/components.hpp"
#include "experiments/calibration.hpp"
#include "experiments/experiment_switches.hpp"
#include "experiments/in_process_ports.hpp"
#include "experiments/main_run.hpp"
#include "experiments/prerequisites.hpp"
#include "facl/policy_file.hpp"
#include "switch/switch_modes.hpp"

namespace tdswitch::experiments {

namespace fs = std::filesystem;

void deploy(const ExperimentContext& x, RunSummary& summary) {
  if (x.request.remote_agents && x.request.remote_switches) {
    const auto schedule = x.main_schedule();
    play_main(x, nullptr, *x.request.remote_agents, *x.request.remote_switches, schedule, summary);
    return;
  }
  const fs::path llp = given_or_pretrained_llp(x, summary);
  auto agents = assembly::make_agents(x.setup, x.names, x.seed);
  assembly::load_llp(agents, x.names, llp, x.setup.llp_kind());
  InProcessAgents agent_port(agents, x.game.observation_size());
  const bool learned = learning_switch::switch_mode_info(x.settings.switch_.mode).needs_hlp;
  const auto hlp = learned ? std::optional(given_or_trained_hlp(x, summary, llp)) : std::nullopt;
  const auto units = assembly::switch_units(x.config, x.names);
  RunSwitches made = deployed_switches(x.setup, x.config, units, agents, hlp, x.seed);
  if (!made.calibration.is_null()) summary.sections["calibration"] = made.calibration;
  InProcessSwitches switches(std::move(made.policies), x.agent_count(), assembly::team_combine_from(x.config));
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
  if (!made.learned.empty())
    facl::write_policy_file(x.request.out / "policies" / "hlp.tdp",
                            assembly::hlp_file(made.learned, units, made.params, x.setup.hlp_kind()));
}

}  // namespace tdswitch::experiments
