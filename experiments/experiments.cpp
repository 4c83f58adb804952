#include "experiments/experiments.hpp"

#include <fmt/format.h>
#include <stdexcept>

#include "assembly/components.hpp"
#include "experiments/deployment.hpp"
#include "experiments/experiment_context.hpp"
#include "experiments/plotting.hpp"
#include "experiments/pretraining.hpp"
#include "experiments/run_output.hpp"
#include "experiments/run_summary.hpp"
#include "experiments/switch_training.hpp"
#include "facl/interrupted.hpp"

namespace tdswitch::experiments {

using assembly::Stage;
using assembly::game_of_experiment;
using assembly::load_hlp;
using assembly::parse_experiment;
using assembly::switch_units;

namespace {

namespace fs = std::filesystem;

// A bad --llp or --hlp is refused before anything is written.
void check_given_policies(const ExperimentContext& x) {
  if (x.request.llp) {
    auto agents = assembly::make_agents(x.setup, x.names, x.seed);
    assembly::load_llp(agents, x.names, *x.request.llp, x.setup.llp_kind());
  }
  if (x.request.hlp) {
    learning_switch::SwitchParams params = assembly::switch_params_from(x.config);
    load_hlp(*x.request.hlp, switch_units(x.config, x.names), params, x.seed, false, x.setup.hlp_kind());
  }
}

// Claims the output folder (RunRecord), runs the experiment's step and writes its summary.
void run(const ExperimentContext& x) {
  const std::string& name = x.request.experiment;
  check_given_policies(x);
  x.main_schedule();  // a schedule that does not fit the game is refused here
  std::optional<RunRecord> record;
  if (x.request.resume) {
    if (!x.checkpointed())
      throw std::invalid_argument("--resume: " + name + " runs are not checkpointed (only *-pretrain and *-deploy resume)");
    if (x.request.claim_output) {
      RunRecord::check_resume(x.request.out, name, x.config.to_yaml());
      if (read_run_status(x.request.out)->status == "complete") {
        fmt::print(stderr, "--resume {}: the run is complete already; nothing to do\n", x.request.out.string());
        return;
      }
    }
    if (x.checkpoint_store().episodes().empty())
      throw facl::CheckpointError("--resume " + x.request.out.string() + ": no checkpoint in " +
                                  x.checkpoint_store().dir().string() + " (was the run started by this version?)");
    if (x.request.claim_output) record.emplace(RunRecord::Resume{}, x.request.out, name, x.config.to_yaml());
  } else if (x.request.claim_output) {
    std::vector<fs::path> inputs(x.request.more_llps);
    if (x.request.llp) inputs.push_back(*x.request.llp);
    if (x.request.hlp) inputs.push_back(*x.request.hlp);
    record.emplace(x.request.out, x.request.force, inputs, name, x.config.to_yaml());
  }
  try {
    prepare_output_folder(x.request.out);
    prepare_output_folder(x.request.out / "policies");
    write_file_atomically(x.request.out / "config.yaml", x.config.to_yaml());
    RunSummary summary;
    summary.experiment = name;
    summary.seed = x.seed;
    switch (x.kind.stage) {
      case Stage::kPretrain: pretrain(x, summary); break;
      case Stage::kSwitchTrain: switch_train(x, summary); break;
      case Stage::kDeploy: deploy(x, summary); break;
    }
    write_run_summary(x.request.out / "summary.json", summary);
    if (x.request.plot) run_plot(x.request.out);
  } catch (const facl::Interrupted&) {
    if (record) record->finish("interrupted");
    throw;
  } catch (...) {
    if (record) record->finish("failed");
    throw;
  }
  if (record) record->finish("complete");
}

}  // namespace

void run_experiment(const RunRequest& request) {
  assembly::episodes_key(request.experiment);  // refuses an unknown experiment before anything is written
  if ((request.remote_agents || request.remote_switches) && parse_experiment(request.experiment).stage != Stage::kDeploy)
    throw std::invalid_argument("only a *-deploy experiment runs with remote agents and switches");
  if (request.config.game() != game_of_experiment(request.experiment))
    throw std::invalid_argument("the configuration is for the " + request.config.game() + ", the experiment '" +
                                request.experiment + "' for the " + game_of_experiment(request.experiment));
  const ExperimentContext context(request);
  run(context);
}

}  // namespace tdswitch::experiments
