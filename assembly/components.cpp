#include "assembly/components.hpp"

#include <algorithm>
#include <fmt/format.h>

#include "assembly/parameters.hpp"
#include "facl/random.hpp"

namespace tdswitch::assembly {

namespace fs = std::filesystem;
using learning_switch::LearningSwitch;
using learning_switch::SwitchParams;

namespace {

facl::PolicyFile policy_file_of(const std::string& kind, const std::vector<std::string>& names,
                                const std::vector<const facl::ActorCritic*>& policies,
                                std::vector<std::pair<std::string, double>> meta = {}) {
  facl::PolicyFile file{kind, std::move(meta), {}};
  for (size_t a = 0; a < names.size(); ++a) {
    file.entries.push_back({names[a] + "/actor", policies[a]->rules().inputs(), policies[a]->actor()});
    file.entries.push_back({names[a] + "/critic", policies[a]->rules().inputs(), policies[a]->critic()});
  }
  return file;
}

// The reward scales, the input kind, and the LLP's calibration (carried: see TdCalibration).
std::vector<std::pair<std::string, double>> hlp_meta(const SwitchParams& p) {
  // What the HLP's two inputs are (SwitchInputKind): a file trained on one kind is refused for another.
  std::vector<std::pair<std::string, double>> meta{
      {"a", p.a}, {"d", p.d}, {"input", static_cast<double>(p.input)}, {"normal_failure", p.normal_failure}};
  for (const auto& [mode, t] : {std::pair{"off", &p.scale_off}, std::pair{"on", &p.scale_on}})
    for (const auto& [what, v] : {std::pair{"mean_median", t->mean_median}, std::pair{"mean_spread", t->mean_spread},
                                  std::pair{"std_median", t->std_median}, std::pair{"std_spread", t->std_spread}})
      meta.emplace_back(fmt::format("{}_{}", mode, what), v);
  return meta;
}

bool has_meta(const facl::PolicyFile& f, const std::string& key) {
  return std::any_of(f.meta.begin(), f.meta.end(), [&](const auto& m) { return m.first == key; });
}

}  // namespace

SwitchParams switch_params_from(const Config& c) {
  const Parameters x = read_parameters(c);
  SwitchParams p = x.switch_.params;
  if (x.switch_.weight_clip > 0) {
    p.learning.weight_min = -x.switch_.weight_clip;
    p.learning.weight_max = x.switch_.weight_clip;
  }
  return p;
}

learning_switch::DetectorParams detector_params_from(const Config& c) {
  const Parameters x = read_parameters(c);
  learning_switch::DetectorParams p = x.switch_.detectors;
  p.filter = x.switch_.params.filter;  // switch.filter also filters the scaled threshold's TD std
  return p;
}

std::vector<facl::FuzzyPartition> switch_inputs_from(const Config& c, double mu_range, double sigma_max) {
  using learning_switch::SwitchInputKind;
  const Parameters x = read_parameters(c);
  const int k = x.switch_.mfs;
  switch (x.switch_.params.input) {
    case SwitchInputKind::kChange: {
      const double r = x.switch_.change_range;
      return {facl::FuzzyPartition(-r, r, k), facl::FuzzyPartition(-r, r, k)};
    }
    case SwitchInputKind::kOutcome:  // the failure ratio, the filtered TD std
      return {facl::FuzzyPartition(0.0, 1.0, k), facl::FuzzyPartition(0.0, sigma_max, k)};
    case SwitchInputKind::kLevel: break;
  }
  return {facl::FuzzyPartition(-mu_range, mu_range, k), facl::FuzzyPartition(0.0, sigma_max, k)};
}

std::vector<controllers::LlpAgent> make_agents(const GameSetup& h, const std::vector<std::string>& names,
                                               std::uint64_t seed) {
  std::vector<controllers::LlpAgent> agents;
  for (const auto& n : names) agents.emplace_back(facl::RuleBase(h.llp_inputs), h.llp, facl::make_rng(seed, "llp/" + n));
  return agents;
}

void load_llp(std::vector<controllers::LlpAgent>& agents, const std::vector<std::string>& names, const fs::path& path,
              const std::string& kind) {
  const facl::PolicyFile file = facl::read_policy_file(path);
  const std::string source = path.string();
  if (file.kind != kind)
    throw facl::PolicyFileError(fmt::format("policy file {}: holds '{}', expected '{}'", source, file.kind, kind));
  for (size_t a = 0; a < agents.size(); ++a) {
    for (const char* part : {"actor", "critic"}) {
      const auto& e = file.entry(names[a] + "/" + part, source);
      facl::check_entry_shape(e, agents[a].policy().rules().inputs(), source);
      const bool actor = std::string(part) == "actor";
      if (actor) {  // the actor's weights are clipped to the action range while learning (docs/design.md 1.3)
        const double lo = agents[a].action_min(), hi = agents[a].action_max();
        for (Eigen::Index l = 0; l < e.params.size(); ++l)
          if (e.params[l] < lo || e.params[l] > hi)
            throw facl::PolicyFileError(fmt::format("policy file {}: entry '{}': weight {} is {}, outside the action "
                                                    "range [{}, {}]", source, e.name, l, e.params[l], lo, hi));
      }
      (actor ? agents[a].policy().actor() : agents[a].policy().critic()) = e.params;
    }
  }
}

facl::PolicyFile llp_file(const std::vector<controllers::LlpAgent>& agents, const std::vector<std::string>& names,
                          const std::string& kind) {
  std::vector<const facl::ActorCritic*> p;
  for (const auto& a : agents) p.push_back(&a.policy());
  return policy_file_of(kind, names, p);
}

// The switches of a run: one per agent, or one "team" switch (switch.scope).
std::vector<std::string> switch_units(const Config& c, const std::vector<std::string>& agents) {
  return read_parameters(c).switch_.scope == SwitchScope::kTeam ? std::vector<std::string>{"team"} : agents;
}

learning_switch::TeamCombine team_combine_from(const Config& c) {
  return read_parameters(c).switch_.team_combine;
}

facl::PolicyFile hlp_file(const std::vector<LearningSwitch*>& switches, const std::vector<std::string>& units,
                          const SwitchParams& params, const std::string& kind) {
  std::vector<const facl::ActorCritic*> p;
  for (const auto* s : switches) p.push_back(&s->policy());
  return policy_file_of(kind, units, p, hlp_meta(params));
}

// A trained HLP carries its own input ranges and reward scales (they may have been calibrated).
std::vector<std::unique_ptr<LearningSwitch>> load_hlp(const fs::path& path, const std::vector<std::string>& units,
                                                      SwitchParams& params, std::uint64_t seed, bool training,
                                                      const std::string& kind) {
  const facl::PolicyFile file = facl::read_policy_file(path);
  const std::string source = path.string();
  if (file.kind != kind)
    throw facl::PolicyFileError(fmt::format("policy file {}: holds '{}', expected '{}'", source, file.kind, kind));
  params.a = file.meta_value("a", source);
  params.d = file.meta_value("d", source);
  if (has_meta(file, "normal_failure")) params.normal_failure = file.meta_value("normal_failure", source);
  // Files written before the input kind was recorded were all trained on kLevel or kChange inputs.
  const auto trained_input = has_meta(file, "input") ? static_cast<int>(file.meta_value("input", source)) : -1;
  if (trained_input >= 0 && !learning_switch::input_kind_runs(trained_input))
    throw facl::PolicyFileError(fmt::format("policy file {}: the HLP was trained with switch.input={}, which was "
                                            "removed (CHANGES.md; docs/results/removed-variants.md says which commit "
                                            "runs it)", source, learning_switch::input_kind_name(trained_input)));
  const auto input = static_cast<int>(params.input);
  const bool td_only = params.input == learning_switch::SwitchInputKind::kLevel ||
                       params.input == learning_switch::SwitchInputKind::kChange;
  if (trained_input >= 0 ? trained_input != input : !td_only)
    throw facl::PolicyFileError(fmt::format("policy file {}: the HLP was trained with switch.input={}, this run has "
                                            "switch.input={} (give the same switch.input, e.g. --config "
                                            "configs/td-switch.yaml for a TD-only switch)", source,
                                            trained_input >= 0 ? learning_switch::input_kind_name(trained_input)
                                                               : "level or change",
                                            learning_switch::input_kind_name(input)));
  if (has_meta(file, "off_std_spread")) {  // files written before the TD scales were recorded have none
    for (auto& [mode, t] : {std::pair{"off", &params.scale_off}, std::pair{"on", &params.scale_on}}) {
      t->mean_median = file.meta_value(fmt::format("{}_mean_median", mode), source);
      t->mean_spread = file.meta_value(fmt::format("{}_mean_spread", mode), source);
      t->std_median = file.meta_value(fmt::format("{}_std_median", mode), source);
      t->std_spread = file.meta_value(fmt::format("{}_std_spread", mode), source);
    }
  }
  std::vector<std::unique_ptr<LearningSwitch>> switches;
  for (const auto& n : units) {
    if (!std::any_of(file.entries.begin(), file.entries.end(), [&](const auto& e) { return e.name == n + "/actor"; }))
      throw facl::PolicyFileError(fmt::format("policy file {}: no switch for '{}'{}", source, n,
                                              n == "team" ? " (was it trained with switch.scope=agent?)"
                                                          : " (was it trained with switch.scope=team?)"));
    const auto& actor = file.entry(n + "/actor", source);
    const auto& critic = file.entry(n + "/critic", source);
    if (actor.inputs.size() != 2)
      throw facl::PolicyFileError(fmt::format("policy file {}: entry '{}' has {} inputs, an HLP has 2", source,
                                              actor.name, actor.inputs.size()));
    facl::check_entry_shape(critic, actor.inputs, source);
    switches.push_back(std::make_unique<LearningSwitch>(facl::RuleBase(actor.inputs), params,
                                                        facl::make_rng(seed, "hlp/" + n), training));
    switches.back()->policy().actor() = actor.params;
    switches.back()->policy().critic() = critic.params;
  }
  return switches;
}

}  // namespace tdswitch::assembly
