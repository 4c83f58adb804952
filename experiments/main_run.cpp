#include "experiments/main_run.hpp"

#include <fmt/format.h>
#include <optional>

#include "assembly/components.hpp"
#include "experiments/episode_loop.hpp"
#include "facl/policy_file.hpp"
#include "facl/random.hpp"

namespace tdswitch::experiments {

using assembly::llp_file;

namespace {

std::pair<int, facl::Checkpoint> resume_checkpoint(const RunRequest& request, const CheckpointStore& store) {
  if (request.resume_episode) return {*request.resume_episode, store.load(*request.resume_episode)};
  auto latest = store.load_latest();
  if (!latest) throw facl::CheckpointError("--resume " + request.out.string() + ": no checkpoint in " + store.dir().string());
  return std::move(*latest);
}

}  // namespace

void play_main(const ExperimentContext& x, std::vector<controllers::LlpAgent>* agents, plant::AgentPort& agent_port,
               plant::SwitchPort& switches, const plant::EnvironmentSchedule& schedule, RunSummary& summary,
               const MainRunSteps& steps) {
  plant::EpisodeDriver driver(x.game, schedule, agent_port, switches, facl::stream_seed(x.seed, "plant"));
  History history(x.names.size());
  std::optional<CheckpointStore> store;
  std::optional<Checkpointing> checkpoints;
  std::optional<std::size_t> keep_rows;
  if (x.checkpointed()) {
    store.emplace(x.checkpoint_store());
    checkpoints.emplace(*store, x.request.checkpoint_cadence, x.request.remote_agents != nullptr,
                        [&](int e, const std::string& driver_bytes) {
                          facl::Checkpoint c;
                          c.add("driver", driver_bytes);
                          facl::StateWriter h;
                          history.save_state(h);
                          c.add("history", h.bytes());
                          if (agents) {
                            facl::StateWriter w;
                            for (const auto& a : *agents) a.save_state(w);
                            c.add("agents", w.bytes());
                          }
                          if (steps.save) steps.save(c);
                          (void)e;
                          return c;
                        });
    if (x.request.resume) {
      auto [e, c] = resume_checkpoint(x.request, *store);
      const std::string source = (store->dir() / fmt::format("ep-{:08d}.ckpt", e)).string();
      auto reader = [&](const char* name) { return facl::StateReader(c.section(name, source), source + " (" + name + ")"); };
      facl::StateReader d = reader("driver");
      driver.load_state(d);
      d.expect_end();
      if (driver.episodes_played() != e) d.fail("the driver is at episode " + std::to_string(driver.episodes_played()));
      facl::StateReader h = reader("history");
      history.load_state(h, static_cast<size_t>(e));
      h.expect_end();
      if (agents) {
        facl::StateReader a = reader("agents");
        for (auto& agent : *agents) agent.load_state(a);
        a.expect_end();
      }
      if (steps.load) steps.load(c, source);
      keep_rows = static_cast<std::size_t>(e) * x.names.size();
      fmt::print(stderr, "resuming {} after episode {} ({})\n", x.request.experiment, e, source);
    }
  }
  EpisodeCsv csv(x.request.out / "episodes.csv", x.names, x.env_names, keep_rows);
  if (checkpoints && !x.request.resume) checkpoints->save(0, Checkpointing::bytes_of(driver));
  Progress progress(x.request.experiment, x.episodes(), x.names, x.request.quiet);
  const Played played = play(driver, x.request.stop, x.episodes(), &csv, &history, &progress, steps.after_episode, x.request.on_episode,
                             checkpoints ? &*checkpoints : nullptr);
  if (steps.after_last_episode) steps.after_last_episode();
  summary.episodes = x.episodes();
  summary.wall_time_s = played.wall_seconds;
  summary.agent_steps = played.agent_steps;
  summary.agent_steps_per_s = played.wall_seconds > 0 ? played.agent_steps / played.wall_seconds : 0.0;
  summary.agents = agents_summary(history, x.names);
  if (agents)
    for (size_t a = 0; a < agents->size(); ++a)
      if (const auto& r = (*agents)[a].review(); r.enabled())
        summary.agents[x.names[a]].learning_spans_reviewed = ReviewSummary{r.kept(), r.undone()};
  summary.team = team_summary(history);
  summary.changes = change_summary(schedule, history, x.names, x.episodes());
  if (agents) facl::write_policy_file(x.request.out / "policies" / "llp.tdp", llp_file(*agents, x.names, x.setup.llp_kind()));
}

}  // namespace tdswitch::experiments
