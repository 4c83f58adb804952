#pragma once
// The policies a run trains on the way when it is given none (docs/design.md 5): the LLP by
// *-pretrain into OUT/pretrain, the HLP by *-switch-train into OUT/switch-train, each with its auto
// budget (auto.pretrain_episodes, auto.switch_train_episodes). The in-process runs and the launcher
// both train them here.
#include <filesystem>
#include <functional>
#include <optional>
#include <stop_token>

#include "assembly/config.hpp"
#include "experiments/experiment_context.hpp"
#include "experiments/run_summary.hpp"

namespace tdswitch::experiments {

enum class Prerequisite { kPretrain, kSwitchTrain };

struct PrerequisiteRequest {
  Prerequisite what = Prerequisite::kPretrain;
  assembly::Config config;                 // the run's own
  std::filesystem::path run_out;  // the run's output folder; the prerequisite goes into a folder of it
  std::optional<std::filesystem::path> llp;  // switch training: the pretrained LLP
  bool resuming = false;  // a prerequisite that finished (its summary.json is written last) is kept
  bool quiet = false;
  std::stop_token stop;  // the run's stop request: the prerequisite stops with it
  // The run's RunRequest::game_setup.
  std::function<assembly::GameSetup(const assembly::Config&, assembly::LearningPhase)> game_setup;
};

// The prerequisite's folder: run_out/pretrain or run_out/switch-train.
std::filesystem::path prerequisite_dir(const std::filesystem::path& run_out, Prerequisite what);

// Trains the prerequisite unless resuming finds it finished; returns its policy file
// (policies/llp.tdp or policies/hlp.tdp in its folder).
std::filesystem::path train_prerequisite(const PrerequisiteRequest& request);

// An in-process run's LLP: its --llp, or one pretrained now; and its HLP: its --hlp, or one
// switch-trained now with `llp`. What was trained is named in summary.json's "prerequisites".
std::filesystem::path given_or_pretrained_llp(const ExperimentContext& x, RunSummary& summary);
std::filesystem::path given_or_trained_hlp(const ExperimentContext& x, RunSummary& summary,
                                           const std::filesystem::path& llp);

}  // namespace tdswitch::experiments
