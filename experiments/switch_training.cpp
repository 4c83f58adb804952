#include "experiments/switch_training.hpp"

#include <Eigen/Dense>
#include <fmt/format.h>
#include <memory>
#include <nlohmann/json.hpp>

#include "assembly/components.hpp"
#include "experiments/calibration.hpp"
#include "experiments/episode_loop.hpp"
#include "experiments/experiment_switches.hpp"
#include "experiments/in_process_ports.hpp"
#include "experiments/main_run.hpp"
#include "experiments/prerequisites.hpp"
#include "experiments/switch_validation.hpp"
#include "facl/policy_file.hpp"
#include "facl/random.hpp"

namespace tdswitch::experiments {

using assembly::hlp_file;
using assembly::load_llp;
using assembly::make_agents;
using assembly::make_schedule;
using assembly::switch_units;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using learning_switch::LearningSwitch;
using learning_switch::SwitchParams;

// Switch training over several LLPs: at each change the next LLP plays, and every switch takes
// that LLP's calibration (a, d and the TD scales of the LLP in play).
struct Calibrated {
  double a, d;
  learning_switch::TdCalibration off, on;
};
struct TrainingLlps {
  std::vector<InProcessAgents::Weights> weights;  // per LLP: its agents' weights
  std::vector<Calibrated> calibrations;           // per LLP; the first one is also validated with
};
// The best validated switch over every candidate and checkpoint, and every validation.
struct BestSwitch {
  std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>> weights;  // per unit: actor, critic
  double score = -1e300;
  int episode = 0, candidate = 0;
  json validations = json::array();
};
// What every candidate of one switch training shares.
struct SwitchTraining {
  std::vector<controllers::LlpAgent> pretrained;
  TrainingLlps llps;
  SwitchParams params;
  SwitchScales scales;
  std::vector<facl::FuzzyPartition> inputs;
  bool validating = false;
  ValidationSchedule validation;
  BestSwitch best;
};

// The weights and calibration of the pretrained LLP `llp` (`agents`), then of every other --llp.
TrainingLlps training_llps(const ExperimentContext& x, const std::vector<controllers::LlpAgent>& agents,
                           const fs::path& llp, const SwitchParams& params, RunSummary& summary) {
  TrainingLlps llps{std::vector<InProcessAgents::Weights>(1), {{params.a, params.d, params.scale_off, params.scale_on}}};
  for (const auto& a : agents) llps.weights[0].emplace_back(a.policy().actor(), a.policy().critic());
  if (x.request.more_llps.empty()) return llps;
  if (!x.settings.switch_train.reset_llp || !x.settings.switch_.calibration.calibrate)
    throw assembly::ConfigError("config: switch training over several --llp needs switch_train.reset_llp=true and "
                                "switch.calibrate=true");
  json list = json::array({llp.string()});
  for (const auto& path : x.request.more_llps) {
    auto other = make_agents(x.setup, x.names, x.seed);
    load_llp(other, x.names, path, x.setup.llp_kind());
    llps.weights.emplace_back();
    for (auto& a : other) llps.weights.back().emplace_back(a.policy().actor(), a.policy().critic());
    const LlpCalibration cal = calibrate_llp(x.setup, other, x.config);
    llps.calibrations.push_back({x.settings.switch_.calibration.a * cal.median_td_std,
                                 x.settings.switch_.calibration.d * cal.median_td_std, cal.off, cal.on});
    list.push_back(path.string());
  }
  summary.sections["llps"] = list;
  return llps;
}

// Deploys the frozen switches of candidate k after episode e on the validation schedule; keeps
// their weights when they score best so far.
void validate_checkpoint(const ExperimentContext& x, int k, int e, const std::vector<LearningSwitch*>& learned,
                         SwitchTraining& t) {
  const assembly::ValidationSettings& validation = x.settings.switch_train.validation;
  const Validation v = validation_run(x, t.pretrained, learned, t.validation, [&](LearningSwitch& copy) {
    const Calibrated& c = t.llps.calibrations[0];  // the LLP validated with
    copy.set_calibration(c.a, c.d, c.off, c.on);
  });
  const double score = v.success - validation.learning_cost * v.learning + validation.reaction_weight * v.reaction;
  t.best.validations.push_back({{"candidate", k}, {"episode", e}, {"success", v.success},
                                {"learning_fraction", v.learning}, {"reaction", v.reaction},
                                {"score", score}});
  if (!(score >= t.best.score)) return;  // ties go to the later checkpoint
  t.best.score = score;
  t.best.episode = e;
  t.best.candidate = k;
  t.best.weights.clear();
  for (const auto* sw : learned) t.best.weights.emplace_back(sw->policy().actor(), sw->policy().critic());
}

// Trains candidate k (0: the run's own, on the main schedule; others: from their own streams and
// schedule), validating it on the way; returns copies of its switches.
std::vector<std::unique_ptr<LearningSwitch>> train_candidate(const ExperimentContext& x, int k, SwitchTraining& t,
                                                             RunSummary& summary) {
  const std::uint64_t seed = k == 0 ? x.seed : facl::stream_seed(x.seed, fmt::format("candidate/{}", k));
  auto trained = t.pretrained;
  if (k > 0) {  // the pretrained weights, with this candidate's own exploration streams
    trained = make_agents(x.setup, x.names, seed);
    for (size_t a = 0; a < trained.size(); ++a)
      trained[a].reset_weights(t.pretrained[a].policy().actor(), t.pretrained[a].policy().critic());
  }
  const auto units = switch_units(x.config, x.names);
  std::vector<std::unique_ptr<LearningSwitch>> hlps;
  for (const auto& u : units)
    hlps.push_back(std::make_unique<LearningSwitch>(facl::RuleBase(t.inputs), t.params, facl::make_rng(seed, "hlp/" + u), true));
  RunSwitches made = training_switches(x.config, std::move(hlps), t.params, t.scales, units.size());
  const std::vector<LearningSwitch*> learned = made.learned;
  InProcessSwitches switches(std::move(made.policies), x.agent_count(), assembly::team_combine_from(x.config));
  InProcessAgents agent_port(trained, x.game.observation_size());
  if (x.settings.switch_train.reset_llp)
    agent_port.reset_at_changes(t.llps.weights, [&](size_t set) {
      const Calibrated& c = t.llps.calibrations[set];
      for (auto* sw : learned) sw->set_calibration(c.a, c.d, c.off, c.on);
    });
  const int every = x.settings.switch_train.validation.every;
  auto validate = [&](int e) {
    if (t.validating && !learned.empty() && ((every > 0 && e % every == 0) || e == x.episodes()))
      validate_checkpoint(x, k, e, learned, t);
  };
  if (k == 0) {
    MainRunSteps steps;
    steps.after_episode = validate;
    play_main(x, &trained, agent_port, switches, x.main_schedule(), summary, steps);
  } else {
    assembly::Config other = x.config;
    other.set("seed", std::to_string(seed % 9000000000000000000ULL), "switch_train.candidates");
    const auto schedule = make_schedule(x.setup, other, "random", x.episodes(), x.settings.switch_train.change_every);
    plant::EpisodeDriver driver(x.game, schedule, agent_port, switches, facl::stream_seed(seed, "plant"));
    Progress progress(fmt::format("{} (candidate {})", x.request.experiment, k + 1), x.episodes(), x.names, x.request.quiet);
    play(driver, x.request.stop, x.episodes(), nullptr, nullptr, &progress, validate);
  }
  // The switches of the last candidate hold the best weights in the end (their other state is
  // the same for every candidate).
  std::vector<std::unique_ptr<LearningSwitch>> copies;
  for (auto* sw : learned) copies.push_back(std::make_unique<LearningSwitch>(*sw));
  return copies;
}

// Puts the best validated weights, with the first LLP's calibration, into `learned`.
void keep_best_switch(const ExperimentContext& x, const SwitchTraining& t, const std::vector<LearningSwitch*>& learned,
                      RunSummary& summary) {
  const Calibrated& c = t.llps.calibrations[0];
  for (size_t u = 0; u < learned.size(); ++u) {
    learned[u]->policy().actor() = t.best.weights[u].first;
    learned[u]->policy().critic() = t.best.weights[u].second;
    learned[u]->set_calibration(c.a, c.d, c.off, c.on);
  }
  summary.sections["validation"] = {{"every", x.settings.switch_train.validation.every},
                                    {"candidates", x.settings.switch_train.candidates},
                                    {"kept_candidate", t.best.candidate},
                                    {"kept_episode", t.best.episode},
                                    {"kept_score", t.best.score},
                                    {"list", t.best.validations}};
}

}  // namespace

void switch_train(const ExperimentContext& x, RunSummary& summary) {
  const fs::path llp = given_or_pretrained_llp(x, summary);
  auto agents = make_agents(x.setup, x.names, x.seed);
  load_llp(agents, x.names, llp, x.setup.llp_kind());
  SwitchParams params = assembly::switch_params_from(x.config);
  // The LLP's calibration, for a scaled or calibrated switch and for the modes that need it.
  std::optional<LlpCalibration> calibration;
  if (x.settings.switch_.calibration.calibrate || learning_switch::switch_mode_info(x.settings.switch_.mode).needs_calibration)
    calibration = calibrate_llp(x.setup, agents, x.config);
  nlohmann::json calibration_summary;
  const SwitchScales scales = switch_scales(x.config, x.settings, calibration, params, calibration_summary);
  if (!calibration_summary.is_null()) summary.sections["calibration"] = calibration_summary;
  // Validation: every switch_train.validate_every episodes the frozen switch is deployed with the
  // (first) pretrained LLP on a validation schedule of its own; the best one is kept. With
  // switch_train.candidates = K > 1, K switches are trained from independent streams (the first one
  // is the run's own, which writes episodes.csv) and the best checkpoint of all of them is kept:
  // switch training is noisy, and some seeds settle on "never learn". With validate_every = 0 each
  // candidate is validated once, at its end, to choose among them.
  const int candidates = x.settings.switch_train.candidates;
  const bool validating = x.settings.switch_train.validation.every > 0 || candidates > 1;
  SwitchTraining t{agents,
                   training_llps(x, agents, llp, params, summary),
                   params,
                   scales,
                   assembly::switch_inputs_from(x.config, scales.mu_range, scales.sigma_max),
                   validating,
                   validating ? make_validation_schedule(x, agents, summary)
                              : ValidationSchedule{plant::EnvironmentSchedule::fixed(x.setup.nominal, {}), {}},
                   {}};
  std::vector<std::unique_ptr<LearningSwitch>> kept;  // the last candidate's switches, to be saved
  for (int k = 0; k < candidates; ++k) kept = train_candidate(x, k, t, summary);
  std::vector<LearningSwitch*> learned;
  for (auto& sw : kept) learned.push_back(sw.get());
  if (!t.best.weights.empty()) keep_best_switch(x, t, learned, summary);
  if (!learned.empty())
    facl::write_policy_file(x.request.out / "policies" / "hlp.tdp",
                            hlp_file(learned, switch_units(x.config, x.names), params, x.setup.hlp_kind()));
}

}  // namespace tdswitch::experiments
