#pragma once
// `tdswitch evaluate --pretrain-seeds ...`: the cross-LLP protocol. For every pretraining seed it
// pretrains an LLP, trains a learning switch for it per switch-training seed, and deploys every
// switch mode on every schedule and deployment seed; optionally one switch trained over several
// LLPs (--train-llps) is deployed with every LLP as well, and so is each learned-switch variant
// (--variant NAME=FILE: its own switch training and deployments with FILE on top of the config,
// on the same LLPs, seeds and schedules, labelled `learned, NAME`). Everything runs in one process on
// --jobs threads, and a run whose folder already holds its summary and the same configuration is
// reused, so an interrupted evaluation resumes.
//
// Definitions (for each LLP and deployment seed, against the `off` run of the same pair; the numbers
// are EvaluationCriteria's, experiments/segment_judgement.hpp):
//   breaking change   a change whose segment succeeds less than `breaking` of the time with learning off
//   reacted           the run's first learning episode in that segment comes at most
//                     `reaction_episodes` after its first failure there (segments where it never
//                     fails do not count)
//   learning fraction the team's learning episodes over all episodes
// Results: OUT/cross_evaluation.md and .json; the runs in OUT/pretrain, OUT/switch-train, OUT/runs.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "assembly/config.hpp"
#include "experiments/experiments.hpp"

namespace tdswitch::studies {

// A learned switch reported beside the default one: `overlay` (YAML) is applied on top of the
// request's config for its switch training and its deployments; the LLPs are the same runs.
struct SwitchVariant {
  std::string name;     // table label `learned, <name>`; run folders end in `-<name>`
  std::string overlay;  // YAML text
  std::string origin;   // where the YAML came from, for messages ("configs/td-switch.yaml")
};
// The variants of `--variant NAME=FILE` arguments, each FILE read and checked on top of `base`.
// ConfigError naming the argument: no '=', an empty or unusable name, a name given twice, a file
// that cannot be read or does not hold valid keys and values.
std::vector<SwitchVariant> read_switch_variants(const std::vector<std::string>& arguments, const assembly::Config& base);
// [{"name": ..., "config": origin}, ...], as the JSON results list them.
nlohmann::json variants_json(const std::vector<SwitchVariant>& variants);

struct CrossEvaluationRequest {
  std::filesystem::path out;
  std::string game = "hallway";
  assembly::Config config{"hallway"};  // applies to every run; seeds, episodes and switch.mode are set per run
  std::vector<std::int64_t> pretrain_seeds;
  std::vector<std::int64_t> switch_seeds{1, 2, 3};
  std::vector<std::int64_t> seeds{11, 12, 13};  // deployment
  std::vector<std::string> schedules;  // names of deployment_schedules()
  std::vector<std::string> modes;  // switch.mode values; "learned" deploys each trained switch
  std::vector<std::int64_t> train_llps;  // pretraining seeds of one switch trained over all of them
  std::vector<SwitchVariant> variants;  // with mode "learned" only
  int jobs = 2;
  bool quiet = false;
};

// A named deployment protocol: schedule, change period, environment seed, episodes.
struct DeploymentSchedule {
  std::string name, game, schedule;
  int change_every = 0;
  std::int64_t env_seed = 0;
  int episodes = 0;
};
const std::vector<DeploymentSchedule>& deployment_schedules();

// One run of the protocol, with what the tables need to know about it.
struct CrossEvaluationJob {
  experiments::RunRequest run;
  double weight = 1;  // episodes, for the progress bar's ETA
  std::int64_t llp = 0;  // pretraining seed (deployment runs, and switch training for one LLP)
  std::string schedule, label;  // deployment runs
  // The table row a run counts in: its mode, "learned", "learned, multi-LLP" or "learned, <variant>"
  // (switch training: the group of the switches it trains).
  std::string group;
  std::string variant;  // the SwitchVariant's name; empty for the default switch and the other modes
  std::int64_t seed = 0;
};
// The runs in the order they must be done: every pretraining before any switch training, every
// switch training before any deployment.
struct CrossEvaluationPlan {
  std::vector<CrossEvaluationJob> pretrain, train, deploy;
};

// Checks the request (ConfigError) and lists its runs; runs nothing. `tdswitch reproduce` runs the
// plans of both games in one pool.
CrossEvaluationPlan plan_cross_evaluation(const CrossEvaluationRequest& request);
// Scores the finished deployments of `plan`, writes OUT/cross_evaluation.md and .json and returns
// the JSON (run folders relative to OUT; the wall time only under "wall_time_s"). `timing` is
// added to the wall-time line (the jobs' CPU time and hosts, studies/sweep_studies).
nlohmann::json score_cross_evaluation(const CrossEvaluationRequest& request, const CrossEvaluationPlan& plan,
                                      double wall_seconds, const std::string& timing = "");
// Plan (written into OUT/plan, studies/sweep_studies), run on the local pool (reusing what is
// done), score.
void run_cross_evaluation(const CrossEvaluationRequest& request);

}  // namespace tdswitch::studies
