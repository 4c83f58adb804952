#include "experiments/prerequisites.hpp"

#include <fmt/format.h>
#include <string>

#include "assembly/parameters.hpp"
#include "experiments/experiments.hpp"

namespace tdswitch::experiments {

namespace fs = std::filesystem;

fs::path prerequisite_dir(const fs::path& run_out, Prerequisite what) {
  return run_out / (what == Prerequisite::kPretrain ? "pretrain" : "switch-train");
}

fs::path train_prerequisite(const PrerequisiteRequest& p) {
  const bool pretrain = p.what == Prerequisite::kPretrain;
  RunRequest sub;  // a part of the run: no claim of its folder, no checkpoints
  sub.experiment = p.config.game() + (pretrain ? "-pretrain" : "-switch-train");
  sub.out = prerequisite_dir(p.run_out, p.what);
  sub.config = p.config;
  sub.quiet = p.quiet;
  sub.stop = p.stop;
  sub.game_setup = p.game_setup;
  const fs::path policy = sub.out / "policies" / (pretrain ? "llp.tdp" : "hlp.tdp");
  if (p.resuming && fs::exists(sub.out / "summary.json")) return policy;
  const auto& budgets = assembly::read_parameters(p.config).experiment;
  if (pretrain) {
    sub.config.set("pretrain.episodes", std::to_string(budgets.auto_pretrain_episodes), "auto");
  } else {
    sub.llp = p.llp;
    sub.config.set("switch_train.episodes", std::to_string(budgets.auto_switch_train_episodes), "auto");
    sub.config.set("env.schedule", "default", "auto");
  }
  if (!p.quiet)
    fmt::print(stderr, "{}: {} one ({} episodes) in {}\n", pretrain ? "no --llp given" : "no --hlp given",
               pretrain ? "pretraining" : "training",
               pretrain ? budgets.auto_pretrain_episodes : budgets.auto_switch_train_episodes, sub.out.string());
  run_experiment(sub);
  return policy;
}

fs::path given_or_pretrained_llp(const ExperimentContext& x, RunSummary& summary) {
  if (x.request.llp) return *x.request.llp;
  const auto& r = x.request;
  const fs::path file = train_prerequisite({Prerequisite::kPretrain, r.config, r.out, std::nullopt, r.resume, r.quiet, r.stop, r.game_setup});
  summary.sections["prerequisites"]["pretrain"] = prerequisite_dir(r.out, Prerequisite::kPretrain).string();
  return file;
}

fs::path given_or_trained_hlp(const ExperimentContext& x, RunSummary& summary, const fs::path& llp) {
  if (x.request.hlp) return *x.request.hlp;
  const auto& r = x.request;
  const fs::path file = train_prerequisite({Prerequisite::kSwitchTrain, r.config, r.out, llp, r.resume, r.quiet, r.stop, r.game_setup});
  summary.sections["prerequisites"]["switch_train"] = prerequisite_dir(r.out, Prerequisite::kSwitchTrain).string();
  return file;
}

}  // namespace tdswitch::experiments
