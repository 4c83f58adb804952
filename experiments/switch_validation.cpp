#include "experiments/switch_validation.hpp"

#include <algorithm>
#include <memory>
#include <optional>

#include "assembly/components.hpp"
#include "experiments/episode_loop.hpp"
#include "experiments/in_process_ports.hpp"
#include "experiments/segment_judgement.hpp"
#include "facl/random.hpp"

namespace tdswitch::experiments {
namespace {

using learning_switch::LearningSwitch;

// Plays the pretrained agents on the validation schedule with `switches`; the same plant stream
// for every switch, so that every checkpoint meets the same episodes.
History play_validation(const ExperimentContext& x, const std::vector<controllers::LlpAgent>& pretrained,
                        const plant::EnvironmentSchedule& schedule, InProcessSwitches& switches) {
  auto agents = pretrained;
  InProcessAgents port(agents, x.game.observation_size());
  plant::EpisodeDriver driver(x.game, schedule, port, switches, facl::stream_seed(x.seed, "validation/plant"));
  History history(x.names.size());
  play(driver, x.request.stop, x.settings.switch_train.validation.episodes, nullptr, &history, nullptr);
  return history;
}

}  // namespace

// The validation schedule: random changes every switch_train.validation_change_every episodes,
// or with switch_train.validation_screen, changes screened against the pretrained LLP. Random
// changes rarely break a policy, so scores on them tie near 1 and cannot rank switches; a screened
// schedule alternates environments that break the LLP (greedy success below EvaluationCriteria::breaking over
// switch_train.screen_episodes) with ones that do not, starting from the nominal one, so that a
// switch scores by reacting to breaking changes and by staying off through the others.
ValidationSchedule make_validation_schedule(const ExperimentContext& x,
                                            const std::vector<controllers::LlpAgent>& pretrained, RunSummary& summary) {
  const assembly::ValidationSettings& validation = x.settings.switch_train.validation;
  const int episodes = validation.episodes;
  const int every = validation.change_every;
  if (!validation.screen)
    return {plant::EnvironmentSchedule::random(x.setup.nominal, every, x.setup.random_ranges,
                                              facl::stream_seed(x.seed, "validation/schedule"), episodes),
            {}};
  const int changes = (episodes - 1) / every;
  const int wanted_breaking = (changes + 1) / 2, wanted_fine = changes / 2;
  const int screen = validation.screen_episodes;
  const int candidates = 20 * std::max(1, changes);
  const auto drawn = plant::EnvironmentSchedule::random(x.setup.nominal, 1, x.setup.random_ranges,
                                                        facl::stream_seed(x.seed, "validation/screen"), candidates + 1);
  std::vector<plant::EnvChange> breaking, fine;
  int screened = 0;
  for (const auto& c : drawn.changes()) {
    if (static_cast<int>(breaking.size()) >= wanted_breaking && static_cast<int>(fine.size()) >= wanted_fine) break;
    auto agents = pretrained;
    const double success = x.greedy_success(agents, drawn.at(c.episode), screen, "validation/screen_plant");
    ++screened;
    auto& list = success < kCriteria.breaking ? breaking : fine;
    if (static_cast<int>(list.size()) < (&list == &breaking ? wanted_breaking : wanted_fine)) list.push_back(c);
  }
  std::vector<plant::EnvChange> schedule;
  std::vector<bool> breaking_changes;
  size_t b = 0, f = 0;
  for (int k = 1; k <= changes; ++k) {  // odd changes break the LLP, even ones do not (while they last)
    auto* from = (k % 2 == 1 && b < breaking.size()) || f >= fine.size() ? &breaking : &fine;
    size_t& i = from == &breaking ? b : f;
    if (i >= from->size()) break;
    schedule.push_back({1 + k * every, (*from)[i++].set});
    breaking_changes.push_back(from == &breaking);
  }
  summary.sections["validation_screen"] = {{"screened", screened}, {"breaking", b}, {"not_breaking", f}};
  return {plant::EnvironmentSchedule::fixed(x.setup.nominal, std::move(schedule)), std::move(breaking_changes)};
}

Validation validation_run(const ExperimentContext& x, const std::vector<controllers::LlpAgent>& pretrained,
                          const std::vector<LearningSwitch*>& learned, const ValidationSchedule& validation,
                          const std::function<void(LearningSwitch&)>& prepare) {
  std::vector<std::unique_ptr<learning_switch::SwitchPolicy>> frozen;
  for (const auto* s : learned) {
    auto copy = std::make_unique<LearningSwitch>(*s);
    copy->set_training(false);
    prepare(*copy);
    frozen.push_back(std::move(copy));
  }
  InProcessSwitches switches(std::move(frozen), x.agent_count(), assembly::team_combine_from(x.config));
  const plant::EnvironmentSchedule& schedule = validation.schedule;
  const int episodes = x.settings.switch_train.validation.episodes;
  const History history = play_validation(x, pretrained, schedule, switches);
  const TeamSummary team = team_summary(history);
  // Reaction: in each breaking segment where the team fails, learning on at most
  // kCriteria.reaction_episodes episodes after the first failure.
  int broken = 0, reacted = 0;
  const auto& changes = schedule.changes();
  for (size_t c = 0; c < changes.size() && c < validation.breaking.size(); ++c) {
    if (!validation.breaking[c]) continue;
    const int begin = changes[c].episode;
    const int end = c + 1 < changes.size() ? changes[c + 1].episode - 1 : episodes;
    std::optional<int> failure, learning;
    for (int e = begin; e <= std::min(end, episodes); ++e) {
      const size_t i = static_cast<size_t>(e - 1);
      bool all = true, any = false;
      for (size_t a = 0; a < x.names.size(); ++a) {
        all = all && history.success[a][i];
        any = any || history.learning[a][i];
      }
      if (!all && !failure) failure = e;
      if (any && !learning) learning = e;
    }
    if (!failure) continue;
    ++broken;
    reacted += learning && *learning - *failure <= kCriteria.reaction_episodes;
  }
  return {team.success_overall, static_cast<double>(team.learning_episodes) / episodes,
          broken ? static_cast<double>(reacted) / broken : 1.0};
}

}  // namespace tdswitch::experiments
