#include "experiments/pretraining.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "assembly/components.hpp"
#include "experiments/episode_loop.hpp"
#include "experiments/in_process_ports.hpp"
#include "experiments/main_run.hpp"
#include "facl/random.hpp"
#include "plant/scripted_opponents.hpp"
#include "plant/territory.hpp"

namespace tdswitch::experiments {

using assembly::make_agents;
using assembly::switch_params_from;

namespace {

using nlohmann::json;

// The territory's sides, each greedy against a scripted opponent in the nominal environment, as
// trained and untrained: the invader against a pure-pursuit defender, the defender against an
// invader that drives straight to the target. Win ratios (a timeout counts for the defender).
json scripted_evaluation(const ExperimentContext& x, std::vector<controllers::LlpAgent>& trained, int episodes) {
  const auto untrained = make_agents(x.setup, x.names, x.seed);
  const double steer_max = x.settings.territory_steer_max;
  struct Match {
    const char* name;
    int learner;
    AgentAgainstScript::Script script;
  };
  const Match matches[] = {{"invader_vs_pure_pursuit_defender", plant::TerritoryGame::kInvader, &plant::pure_pursuit_defender},
                           {"defender_vs_straight_to_goal_invader", plant::TerritoryGame::kDefender,
                            &plant::straight_to_goal_invader}};
  json out{{"episodes", episodes}};
  for (const auto& m : matches) {
    for (const bool is_trained : {true, false}) {
      controllers::LlpAgent agent = is_trained ? trained[m.learner] : untrained[m.learner];
      AgentAgainstScript port(agent, m.learner, m.script, steer_max, x.game.observation_size());
      InProcessSwitches off = fixed_switches(x.agent_count(), false, switch_params_from(x.config));
      const auto fixed = plant::EnvironmentSchedule::fixed(x.setup.nominal, {});
      plant::EpisodeDriver driver(x.game, fixed, port, off, facl::stream_seed(x.seed, "plant/scripted"));
      History history(x.names.size());
      play(driver, x.request.stop, episodes, nullptr, &history, nullptr);
      const auto& wins = history.success[m.learner];
      out[m.name][is_trained ? "trained" : "untrained"] =
          static_cast<double>(std::count(wins.begin(), wins.end(), 1)) / episodes;
    }
  }
  return out;
}

// The best greedy policy so far, and the validations behind it (checkpointed with the run).
struct KeptPolicy {
  std::vector<controllers::LlpAgent> best;
  double best_success = -1.0;
  int best_episode = 0;
  json checkpoints = json::array();

  void save(facl::Checkpoint& c) const {
    facl::StateWriter w;
    w.put(best_success);
    w.put(static_cast<std::int32_t>(best_episode));
    w.put_string(checkpoints.dump());
    w.put(static_cast<std::int32_t>(best.size()));
    for (const auto& a : best) a.save_state(w);
    c.add("pretrain", w.bytes());
  }
  void load(const facl::Checkpoint& c, const std::string& source, const std::vector<controllers::LlpAgent>& agents) {
    facl::StateReader r(c.section("pretrain", source), source + " (pretrain)");
    best_success = r.get<double>();
    best_episode = r.get<std::int32_t>();
    checkpoints = json::parse(r.get_string());
    const auto kept = r.get<std::int32_t>();
    best.clear();
    if (kept != 0 && kept != static_cast<std::int32_t>(agents.size())) r.fail("a best policy of another team size");
    if (kept > 0) best = agents;
    for (auto& a : best) a.load_state(r);
    r.expect_end();
  }
};

}  // namespace

// LLP learning always on in a fixed environment. With constant rates the policy keeps moving
// (success can fall from 1.0 to 0.1 within a few thousand episodes), so every
// pretrain.checkpoint_every episodes the greedy policy is validated and the best one is kept;
// the final evaluation plays fresh episodes with the kept policy.
void pretrain(const ExperimentContext& x, RunSummary& summary) {
  auto agents = make_agents(x.setup, x.names, x.seed);
  if (x.request.llp) assembly::load_llp(agents, x.names, *x.request.llp, x.setup.llp_kind());
  InProcessAgents agent_port(agents, x.game.observation_size());
  InProcessSwitches always_on = fixed_switches(x.agent_count(), true, switch_params_from(x.config));
  const auto schedule = x.main_schedule();

  const int every = x.settings.pretrain.checkpoint_every;
  const int validation = x.settings.pretrain.checkpoint_episodes;
  KeptPolicy kept;
  MainRunSteps steps;
  steps.after_episode = [&](int e) {
    if (every == 0 || (e % every != 0 && e != x.episodes())) return;
    const double success = x.greedy_success(agents, schedule.at(e), validation, "plant/checkpoint");
    kept.checkpoints.push_back({{"episode", e}, {"greedy_success", success}});
    if (success >= kept.best_success) {
      kept.best_success = success;
      kept.best_episode = e;
      kept.best = agents;
    }
  };
  steps.after_last_episode = [&] {
    for (size_t a = 0; a < kept.best.size(); ++a)
      agents[a].reset_weights(kept.best[a].policy().actor(), kept.best[a].policy().critic());
  };
  steps.save = [&](facl::Checkpoint& c) { kept.save(c); };
  steps.load = [&](const facl::Checkpoint& c, const std::string& source) { kept.load(c, source, agents); };
  play_main(x, &agents, agent_port, always_on, schedule, summary, steps);
  if (every > 0)
    summary.sections["checkpoints"] = {{"every", every},
                                       {"validation_episodes", validation},
                                       {"kept_episode", kept.best_episode},
                                       {"kept_greedy_success", kept.best_success},
                                       {"list", kept.checkpoints}};

  const int eval = x.settings.pretrain.eval_episodes;
  if (eval > 0 && !x.setup.cooperative) {
    summary.sections["scripted_evaluation"] = scripted_evaluation(x, agents, eval);
    return;
  }
  if (eval > 0)
    summary.sections["greedy_evaluation"] = {
        {"episodes", eval},
        {"success_ratio", x.greedy_success(agents, schedule.at(x.episodes()), eval, "plant/evaluation")}};
}

}  // namespace tdswitch::experiments
