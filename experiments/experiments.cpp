#include "experiments/experiments.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <memory>
#include <cmath>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "experiments/calibration.hpp"
#include "experiments/in_process_ports.hpp"
#include "experiments/progress.hpp"
#include "experiments/run_output.hpp"
#include "experiments/run_summary.hpp"
#include "assembly/settings.hpp"
#include "controllers/llp_agent.hpp"
#include "facl/policy_file.hpp"
#include "facl/random.hpp"
#include "plant/episode_driver.hpp"
#include "assembly/components.hpp"
#include "assembly/game_setup.hpp"
#include "plant/scripted_opponents.hpp"
#include "plant/territory.hpp"
#include "switch/learning_switch.hpp"
#include "experiments/segment_judgement.hpp"
#include "switch/team.hpp"

extern char** environ;

namespace tdswitch::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using learning_switch::LearningSwitch;
using learning_switch::SwitchParams;

// ---- Playing episodes and summarising them ------------------------------------------------------

// What is kept of every episode, per agent, for the summary.
struct History {
  std::vector<std::vector<std::uint8_t>> learning, success;
  std::vector<std::vector<float>> success_ratio;
  explicit History(size_t agents) : learning(agents), success(agents), success_ratio(agents) {}
  void save_state(facl::StateWriter& out) const {
    for (size_t a = 0; a < learning.size(); ++a) {
      out.put_bytes(learning[a]);
      out.put_bytes(success[a]);
      out.put_doubles(std::vector<double>(success_ratio[a].begin(), success_ratio[a].end()));  // floats exactly
    }
  }
  void load_state(facl::StateReader& in, size_t episodes) {
    for (size_t a = 0; a < learning.size(); ++a) {
      learning[a] = in.get_bytes();
      success[a] = in.get_bytes();
      const auto ratio = in.get_doubles();
      success_ratio[a].assign(ratio.begin(), ratio.end());
      if (learning[a].size() != episodes || success[a].size() != episodes || ratio.size() != episodes)
        in.fail("the history holds " + std::to_string(learning[a].size()) + " episodes, the checkpoint is of episode " +
                std::to_string(episodes));
    }
  }
  void add(std::span<const plant::EpisodeRecord> records) {
    for (const auto& r : records) {
      learning[r.agent].push_back(r.learning_on);
      success[r.agent].push_back(r.success);
      success_ratio[r.agent].push_back(static_cast<float>(r.success_ratio));
    }
  }
};

struct Played {
  double wall_seconds = 0.0;
  std::int64_t agent_steps = 0;
};

// The main run's checkpoints: when to save and what. `build(e, driver)` makes the checkpoint of
// the state after episode e from the driver's saved bytes and the run's other components.
class Checkpointing final {
 public:
  using Build = std::function<facl::Checkpoint(int episode, const std::string& driver)>;
  // `snapshot`: keep the driver's bytes after every episode, so that a failure in the middle of
  // an episode (a deployed plant's ports throw) still saves the last complete one.
  Checkpointing(CheckpointStore& store, CheckpointCadence cadence, bool snapshot, Build build)
      : store_(store), clock_(cadence), snapshot_(snapshot), build_(std::move(build)) {}

  void after_episode(int e, const plant::EpisodeDriver& driver, bool last) {
    if (snapshot_) {
      driver_bytes_ = bytes_of(driver);
      at_ = e;
    }
    if (last || clock_.due(e)) save(e, snapshot_ ? driver_bytes_ : bytes_of(driver));
  }
  void stopped(int e, const plant::EpisodeDriver& driver) {
    save(e, snapshot_ ? driver_bytes_ : bytes_of(driver));
    store_.wait();
  }
  void finish() { store_.wait(); }  // the last write must be on disk before the run says complete
  // A failure mid-episode: the snapshot of the last complete episode, if any (best effort).
  void failed() {
    if (!snapshot_ || at_ < 0) return;
    try {
      store_.wait();
      store_.save(at_, build_(at_, driver_bytes_), false);  // not fsync'ed: a stopped plant ends within 100 ms
      fmt::print(stderr, "saved the checkpoint of episode {} in {}\n", at_, store_.dir().string());
    } catch (const std::exception& e) {
      fmt::print(stderr, "could not save the checkpoint of episode {}: {}\n", at_, e.what());
    }
  }
  void save(int e, const std::string& driver) {
    store_.save_async(e, build_(e, driver));
    clock_.saved();
  }
  static std::string bytes_of(const plant::EpisodeDriver& driver) {
    facl::StateWriter w;
    driver.save_state(w);
    return w.bytes();
  }

 private:
  CheckpointStore& store_;
  CheckpointClock clock_;
  bool snapshot_;
  Build build_;
  std::string driver_bytes_;
  int at_ = -1;
};

Played play(plant::EpisodeDriver& driver, int episodes, EpisodeCsv* csv, History* history, Progress* progress,
            const std::function<void(int)>& after_episode = {},
            const std::function<void(std::span<const plant::EpisodeRecord>)>& on_records = {},
            Checkpointing* checkpoints = nullptr) {
  const auto start = std::chrono::steady_clock::now();
  const std::int64_t steps_before = driver.agent_steps();
  std::span<const plant::EpisodeRecord> last;
  for (int e = driver.episodes_played(); e < episodes; ++e) {  // a resumed driver has played some
    try {
      last = driver.play_episode();
    } catch (...) {
      if (checkpoints) checkpoints->failed();
      throw;
    }
    if (csv) csv->write(last);
    if (history) history->add(last);
    if (progress) progress->update(e + 1, last);
    if (after_episode) after_episode(e + 1);
    if (on_records) on_records(last);
    if (checkpoints) checkpoints->after_episode(e + 1, driver, e + 1 == episodes);
    if (const int sig = stop_signal().load(std::memory_order_relaxed); sig != 0 && e + 1 < episodes) {
      if (checkpoints) checkpoints->stopped(e + 1, driver);
      throw RunInterrupted("stopped by signal " + std::to_string(sig) + " after episode " + std::to_string(e + 1));
    }
  }
  if (checkpoints) checkpoints->finish();
  if (progress) progress->finish(episodes, last);
  return {std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
          driver.agent_steps() - steps_before};
}

// One agent's view of the segment [begin, end] (1-based episodes).
AgentChangeSummary agent_change_summary(const History& h, size_t a, int begin, int end) {
  AgentChangeSummary s;
  std::optional<int> dipped;
  int successes = 0;
  for (int e = begin; e <= end; ++e) {
    const size_t i = static_cast<size_t>(e - 1);
    if (!h.success[a][i] && !s.first_failure) s.first_failure = e;
    if (h.learning[a][i]) {
      ++s.learning_episodes;
      if (!s.first_learning) s.first_learning = e;
    }
    successes += h.success[a][i];
    if (h.success_ratio[a][i] < kCriteria.recovered && !dipped) dipped = e;
    if (dipped && !s.recovered_episode && h.success_ratio[a][i] >= kCriteria.recovered) s.recovered_episode = e;
  }
  if (s.first_learning) s.episodes_until_learning_on = *s.first_learning - begin;
  s.segment_success = static_cast<double>(successes) / (end - begin + 1);
  // The tail, and its greedy and learning episodes apart: a learning episode explores, so a tail
  // can fail where the policy itself still succeeds.
  int tail = 0, tail_learning_successes = 0;
  const int tail_begin = std::max(begin, end - kCriteria.tail_episodes + 1);
  for (int e = tail_begin; e <= end; ++e) {
    const size_t i = static_cast<size_t>(e - 1);
    tail += h.success[a][i];
    s.last100_learning_episodes += h.learning[a][i];
    tail_learning_successes += h.learning[a][i] && h.success[a][i];
  }
  const int tail_episodes = end - tail_begin + 1, tail_greedy = tail_episodes - s.last100_learning_episodes;
  s.last100_success = static_cast<double>(tail) / tail_episodes;
  if (tail_greedy > 0) s.last100_greedy_success = static_cast<double>(tail - tail_learning_successes) / tail_greedy;
  if (s.last100_learning_episodes > 0)
    s.last100_learning_success = static_cast<double>(tail_learning_successes) / s.last100_learning_episodes;
  // A switch is *stuck* in a failing segment that it leaves with learning off (experiments/segment_judgement).
  for (int e = std::max(begin, end - kCriteria.stuck_window + 1); e <= end; ++e)
    s.last20_learning_episodes += h.learning[a][static_cast<size_t>(e - 1)];
  // Back at the recovered level: the success ratio (plant::kSuccessWindow episodes), after it first
  // fell below that level in this segment; the change episode itself when it never fell.
  if (!dipped) s.recovered_episode = begin;
  if (s.recovered_episode) s.episodes_until_recovered = *s.recovered_episode - begin;
  return s;
}

std::vector<ChangeSummary> change_summary(const plant::EnvironmentSchedule& schedule, const History& h,
                                          const std::vector<std::string>& names, int episodes) {
  std::vector<ChangeSummary> changes;
  const auto& list = schedule.changes();
  for (size_t c = 0; c < list.size(); ++c) {
    const int begin = list[c].episode;  // 1-based
    if (begin > episodes) break;
    const int end = c + 1 < list.size() ? std::min(list[c + 1].episode - 1, episodes) : episodes;
    ChangeSummary entry{begin, end, {}, {}};
    for (const auto& [k, v] : schedule.at(begin).values()) entry.environment[k] = v;
    for (size_t a = 0; a < names.size(); ++a) entry.agents[names[a]] = agent_change_summary(h, a, begin, end);
    changes.push_back(std::move(entry));
  }
  return changes;
}

std::map<std::string, AgentSummary> agents_summary(const History& h, const std::vector<std::string>& names) {
  std::map<std::string, AgentSummary> agents;
  for (size_t a = 0; a < names.size(); ++a) {
    const auto& l = h.learning[a];
    const auto& s = h.success[a];
    const double n = static_cast<double>(s.size());
    agents[names[a]] = {static_cast<int>(s.size()), static_cast<int>(std::count(l.begin(), l.end(), 1)),
                        n > 0 ? std::count(s.begin(), s.end(), 1) / n : 0.0,
                        h.success_ratio[a].empty() ? 0.0 : h.success_ratio[a].back(), std::nullopt};
  }
  return agents;
}

// The team's view: a success when every agent succeeded, a learning episode when any agent learned.
TeamSummary team_summary(const History& h) {
  const size_t episodes = h.success.empty() ? 0 : h.success[0].size();
  int learning = 0, success = 0;
  for (size_t e = 0; e < episodes; ++e) {
    bool any = false, all = true;
    for (size_t a = 0; a < h.success.size(); ++a) {
      any = any || h.learning[a][e];
      all = all && h.success[a][e];
    }
    learning += any;
    success += all;
  }
  return {static_cast<int>(episodes), learning, episodes ? static_cast<double>(success) / episodes : 0.0};
}

void run_plot(const fs::path& out) {
  const fs::path self = fs::read_symlink("/proc/self/exe");
  const std::string tool = (self.parent_path() / "tdswitch-plot").string();
  const std::string dir = out.string();
  std::vector<char*> argv{const_cast<char*>(tool.c_str()), const_cast<char*>(dir.c_str()), nullptr};
  pid_t pid = 0;
  if (::posix_spawn(&pid, tool.c_str(), nullptr, nullptr, argv.data(), environ) != 0)
    throw RunError(fmt::format("--plot: cannot start '{}'", tool));
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw RunError(fmt::format("--plot: '{}' failed (exit status {})", tool, WEXITSTATUS(status)));
}

// ---- The experiments ------------------------------------------------------------------------------

class ExperimentRun {
 public:
  explicit ExperimentRun(const RunRequest& r)
      : request_(r),
        kind_(parse_experiment(r.experiment)),
        config_(r.config),
        settings_(experiment_settings(config_, kind_)),
        seed_(settings_.seed),
        setup_(make_game_setup(game_name(kind_.game), config_,
                               kind_.stage == Stage::kDeploy ? LearningPhase::kDeployment : LearningPhase::kTraining)),
        game_(*setup_.game),
        names_(game_.agent_names()),
        env_names_(setup_.env_names()) {}

  void run() {
    const std::string& name = request_.experiment;
    check_given_policies();  // a bad --llp or --hlp is refused before anything is written
    main_schedule();         // so is a schedule that does not fit the game
    std::optional<RunRecord> record;
    if (request_.resume) {
      if (!checkpointed())
        throw std::invalid_argument("--resume: " + name + " runs are not checkpointed (only *-pretrain and *-deploy resume)");
      if (request_.claim_output) {
        RunRecord::check_resume(request_.out, name, config_.to_yaml());
        if (read_run_status(request_.out)->status == "complete") {
          fmt::print(stderr, "--resume {}: the run is complete already; nothing to do\n", request_.out.string());
          return;
        }
      }
      if (checkpoint_store().episodes().empty())
        throw facl::CheckpointError("--resume " + request_.out.string() + ": no checkpoint in " +
                                    checkpoint_store().dir().string() + " (was the run started by this version?)");
      if (request_.claim_output) record.emplace(RunRecord::Resume{}, request_.out, name, config_.to_yaml());
    } else if (request_.claim_output) {
      std::vector<fs::path> inputs(request_.more_llps);
      if (request_.llp) inputs.push_back(*request_.llp);
      if (request_.hlp) inputs.push_back(*request_.hlp);
      record.emplace(request_.out, request_.force, inputs, name, config_.to_yaml());
    }
    try {
      prepare_output_folder(request_.out);
      prepare_output_folder(request_.out / "policies");
      write_file_atomically(request_.out / "config.yaml", config_.to_yaml());
      RunSummary summary;
      summary.experiment = name;
      summary.seed = seed_;
      switch (kind_.stage) {
        case Stage::kPretrain: pretrain(summary); break;
        case Stage::kSwitchTrain: switch_train(summary); break;
        case Stage::kDeploy: deploy(summary); break;
      }
      write_run_summary(request_.out / "summary.json", summary);
      if (request_.plot) run_plot(request_.out);
    } catch (const RunInterrupted&) {
      if (record) record->finish("interrupted");
      throw;
    } catch (...) {
      if (record) record->finish("failed");
      throw;
    }
    if (record) record->finish("complete");
  }

 private:
  void check_given_policies() {
    if (request_.llp) {
      auto agents = make_agents(setup_, names_, seed_);
      load_llp(agents, names_, *request_.llp, setup_.llp_kind());
    }
    if (request_.hlp) {
      SwitchParams params = switch_params_from(config_);
      load_hlp(*request_.hlp, switch_units(config_, names_), params, seed_, false, setup_.hlp_kind());
    }
  }

  int episodes() const { return settings_.episodes; }

  // The LLP given with --llp, or one pretrained now into OUT/pretrain with the auto budget.
  fs::path pretrained_llp(RunSummary& summary) {
    if (request_.llp) return *request_.llp;
    RunRequest sub = request_;
    sub.claim_output = false;  // a part of this run
    sub.checkpoint_role.clear();
    sub.resume = false;
    sub.experiment = setup_.name + "-pretrain";
    sub.out = request_.out / "pretrain";
    // Resumed: a prerequisite that finished (its summary is written last) is not trained again.
    if (request_.resume && fs::exists(sub.out / "summary.json")) return sub.out / "policies" / "llp.tdp";
    sub.plot = false;
    sub.config.set("pretrain.episodes", std::to_string(settings_.auto_pretrain_episodes), "auto");
    if (!request_.quiet) fmt::print(stderr, "no --llp given: pretraining one ({} episodes) in {}\n",
                                    settings_.auto_pretrain_episodes, sub.out.string());
    ExperimentRun(sub).run();
    summary.sections["prerequisites"]["pretrain"] = sub.out.string();
    return sub.out / "policies" / "llp.tdp";
  }

  fs::path trained_hlp(RunSummary& summary, const fs::path& llp) {
    if (request_.hlp) return *request_.hlp;
    RunRequest sub = request_;
    sub.claim_output = false;  // a part of this run
    sub.checkpoint_role.clear();
    sub.resume = false;
    sub.experiment = setup_.name + "-switch-train";
    sub.out = request_.out / "switch-train";
    if (request_.resume && fs::exists(sub.out / "summary.json")) return sub.out / "policies" / "hlp.tdp";
    sub.llp = llp;
    sub.plot = false;
    sub.config.set("switch_train.episodes", std::to_string(settings_.auto_switch_train_episodes), "auto");
    sub.config.set("env.schedule", "default", "auto");
    if (!request_.quiet) fmt::print(stderr, "no --hlp given: training one ({} episodes) in {}\n",
                                    settings_.auto_switch_train_episodes, sub.out.string());
    ExperimentRun(sub).run();
    summary.sections["prerequisites"]["switch_train"] = sub.out.string();
    return sub.out / "policies" / "hlp.tdp";
  }

  std::pair<int, facl::Checkpoint> resume_checkpoint(const CheckpointStore& store) const {
    if (request_.resume_episode) return {*request_.resume_episode, store.load(*request_.resume_episode)};
    auto latest = store.load_latest();
    if (!latest) throw facl::CheckpointError("--resume " + request_.out.string() + ": no checkpoint in " + store.dir().string());
    return std::move(*latest);
  }

  // What else a checkpoint of the main run holds, beyond the driver, the history and the agents:
  // the switches' state, pretraining's best policy so far.
  struct Extra {
    std::function<void(facl::Checkpoint&)> save;
    std::function<void(const facl::Checkpoint&, const std::string& source)> load;
  };

  bool checkpointed() const { return !request_.checkpoint_role.empty() && kind_.stage != Stage::kSwitchTrain; }
  CheckpointStore checkpoint_store() const {
    return CheckpointStore(request_.out, {request_.experiment, config_hash(config_.to_yaml()), request_.checkpoint_role});
  }

  // Plays `episodes` in `schedule` with the given switch port; writes CSV and summary. Resumed, it
  // first loads the driver, history, agents and `extra` from the checkpoint and cuts the CSV there.
  void play_main(std::vector<controllers::LlpAgent>* agents, plant::AgentPort& agent_port, plant::SwitchPort& switches,
                 const plant::EnvironmentSchedule& schedule, RunSummary& summary,
                 const std::function<void(int)>& after_episode = {}, const Extra& extra = {}) {
    plant::EpisodeDriver driver(game_, schedule, agent_port, switches, facl::stream_seed(seed_, "plant"));
    History history(names_.size());
    std::optional<CheckpointStore> store;
    std::optional<Checkpointing> checkpoints;
    std::optional<std::size_t> keep_rows;
    if (checkpointed()) {
      store.emplace(checkpoint_store());
      checkpoints.emplace(*store, request_.checkpoint_cadence, request_.remote_agents != nullptr,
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
                            if (extra.save) extra.save(c);
                            (void)e;
                            return c;
                          });
      if (request_.resume) {
        auto [e, c] = resume_checkpoint(*store);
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
        if (extra.load) extra.load(c, source);
        keep_rows = static_cast<std::size_t>(e) * names_.size();
        fmt::print(stderr, "resuming {} after episode {} ({})\n", request_.experiment, e, source);
      }
    }
    EpisodeCsv csv(request_.out / "episodes.csv", names_, env_names_, keep_rows);
    if (checkpoints && !request_.resume) checkpoints->save(0, Checkpointing::bytes_of(driver));
    Progress progress(request_.experiment, episodes(), names_, request_.quiet);
    const Played played = play(driver, episodes(), &csv, &history, &progress, after_episode, request_.on_episode,
                               checkpoints ? &*checkpoints : nullptr);
    if (after_episode_done_) after_episode_done_();
    summary.episodes = episodes();
    summary.wall_time_s = played.wall_seconds;
    summary.agent_steps = played.agent_steps;
    summary.agent_steps_per_s = played.wall_seconds > 0 ? played.agent_steps / played.wall_seconds : 0.0;
    summary.agents = agents_summary(history, names_);
    if (agents)
      for (size_t a = 0; a < agents->size(); ++a)
        if (const auto& r = (*agents)[a].review(); r.enabled())
          summary.agents[names_[a]].learning_spans_reviewed = ReviewSummary{r.kept(), r.undone()};
    summary.team = team_summary(history);
    summary.changes = change_summary(schedule, history, names_, episodes());
    if (agents) facl::write_policy_file(request_.out / "policies" / "llp.tdp", llp_file(*agents, names_, setup_.llp_kind()));
  }

  // The schedule of this run's own episodes.
  plant::EnvironmentSchedule main_schedule() const {
    if (kind_.stage == Stage::kPretrain) return make_schedule(setup_, config_, "fixed", episodes(), env_change_every());
    if (kind_.stage == Stage::kSwitchTrain)
      return make_schedule(setup_, config_, "random", episodes(), settings_.switch_train.change_every);
    return make_schedule(setup_, config_, setup_.deploy_schedule, episodes(), env_change_every());
  }

  int env_change_every() const { return settings_.env_change_every; }
  int agent_count() const { return static_cast<int>(names_.size()); }

  // Greedy success ratio of the agents' current weights: learning off, `episodes` episodes in `env`,
  // start positions from their own stream, played by copies so that training is not disturbed (the
  // agents' span reviews never see these episodes).
  double greedy_success(const std::vector<controllers::LlpAgent>& agents, const plant::Environment& env, int episodes,
                        const std::string& stream) {
    std::vector<controllers::LlpAgent> copies = agents;
    InProcessAgents port(copies, game_.observation_size());
    InProcessSwitches off = fixed_switches(agent_count(), false, switch_params_from(config_));
    const auto fixed = plant::EnvironmentSchedule::fixed(env, {});
    plant::EpisodeDriver driver(game_, fixed, port, off, facl::stream_seed(seed_, stream));
    History history(names_.size());
    play(driver, episodes, nullptr, &history, nullptr);
    const auto& s = history.success[0];
    return static_cast<double>(std::count(s.begin(), s.end(), 1)) / episodes;
  }

  // LLP learning always on in a fixed environment. With constant rates the policy keeps moving
  // (success can fall from 1.0 to 0.1 within a few thousand episodes), so every
  // pretrain.checkpoint_every episodes the greedy policy is validated and the best one is kept;
  // the final evaluation plays fresh episodes with the kept policy.
  void pretrain(RunSummary& summary) {
    auto agents = make_agents(setup_, names_, seed_);
    if (request_.llp) load_llp(agents, names_, *request_.llp, setup_.llp_kind());
    InProcessAgents agent_port(agents, game_.observation_size());
    InProcessSwitches always_on = fixed_switches(agent_count(), true, switch_params_from(config_));
    const auto schedule = main_schedule();

    const int every = settings_.pretrain.checkpoint_every;
    const int validation = settings_.pretrain.checkpoint_episodes;
    std::vector<controllers::LlpAgent> best;
    double best_success = -1.0;
    int best_episode = 0;
    json checkpoints = json::array();
    auto checkpoint = [&](int e) {
      if (every == 0 || (e % every != 0 && e != episodes())) return;
      const double success = greedy_success(agents, schedule.at(e), validation, "plant/checkpoint");
      checkpoints.push_back({{"episode", e}, {"greedy_success", success}});
      if (success >= best_success) {
        best_success = success;
        best_episode = e;
        best = agents;
      }
    };
    after_episode_done_ = [&] {
      if (best.empty()) return;
      for (size_t a = 0; a < agents.size(); ++a)
        agents[a].reset_weights(best[a].policy().actor(), best[a].policy().critic());
    };
    Extra extra;  // the best greedy policy so far, and the validations behind it
    extra.save = [&](facl::Checkpoint& c) {
      facl::StateWriter w;
      w.put(best_success);
      w.put(static_cast<std::int32_t>(best_episode));
      w.put_string(checkpoints.dump());
      w.put(static_cast<std::int32_t>(best.size()));
      for (const auto& a : best) a.save_state(w);
      c.add("pretrain", w.bytes());
    };
    extra.load = [&](const facl::Checkpoint& c, const std::string& source) {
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
    };
    play_main(&agents, agent_port, always_on, schedule, summary, checkpoint, extra);
    after_episode_done_ = {};
    if (every > 0)
      summary.sections["checkpoints"] = {{"every", every}, {"validation_episodes", validation}, {"kept_episode", best_episode},
                                {"kept_greedy_success", best_success}, {"list", checkpoints}};

    const int eval = settings_.pretrain.eval_episodes;
    if (eval > 0 && !setup_.cooperative) {
      summary.sections["scripted_evaluation"] = scripted_evaluation(agents, eval);
      return;
    }
    if (eval > 0)
      summary.sections["greedy_evaluation"] = {
          {"episodes", eval},
          {"success_ratio", greedy_success(agents, schedule.at(episodes()), eval, "plant/evaluation")}};
  }

  // The territory's sides, each greedy against a scripted opponent in the nominal environment, as
  // trained and untrained: the invader against a pure-pursuit defender, the defender against an
  // invader that drives straight to the target. Win ratios (a timeout counts for the defender).
  json scripted_evaluation(std::vector<controllers::LlpAgent>& trained, int episodes) {
    const auto untrained = make_agents(setup_, names_, seed_);
    const double steer_max = settings_.territory_steer_max;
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
        AgentAgainstScript port(agent, m.learner, m.script, steer_max, game_.observation_size());
        InProcessSwitches off = fixed_switches(agent_count(), false, switch_params_from(config_));
        const auto fixed = plant::EnvironmentSchedule::fixed(setup_.nominal, {});
        plant::EpisodeDriver driver(game_, fixed, port, off, facl::stream_seed(seed_, "plant/scripted"));
        History history(names_.size());
        play(driver, episodes, nullptr, &history, nullptr);
        const auto& wins = history.success[m.learner];
        out[m.name][is_trained ? "trained" : "untrained"] =
            static_cast<double>(std::count(wins.begin(), wins.end(), 1)) / episodes;
      }
    }
    return out;
  }

  // The switch's scales from greedy episodes of the LLP in the nominal environment (docs/design.md 4.5):
  // the HLP's input ranges and the reward scales a and d, each a configured multiple of the median
  // TD std seen. (The threshold baseline keeps its absolute switch.threshold.) The same episodes give
  // the change detectors' TdCalibration, from the statistic each switch unit sees (with scope team,
  // the team-combined one); with switch.calibrate=false they are played for the detectors only.
  struct SwitchScales {
    double mu_range, sigma_max, threshold;
    learning_switch::TdCalibration td{};
    double success_level = 0;  // success-threshold: the calibrated greedy success minus the margin
  };
  SwitchScales switch_scales(std::vector<controllers::LlpAgent>& agents, SwitchParams& params, RunSummary& summary) {
    const auto& sw = settings_.switch_;
    SwitchScales scales{sw.mu_range, sw.sigma_max, sw.threshold};
    const bool detector = sw.mode == SwitchMode::kDetector || sw.mode == SwitchMode::kSuccessThreshold;
    if (!sw.calibration.calibrate && !detector) return scales;
    const LlpCalibration cal = calibrate_llp(setup_, agents, config_);
    scales.td = cal.off;
    scales.success_level = cal.greedy_success - sw.success_margin;
    summary.sections["calibration"] = calibration_json(cal);
    if (!sw.calibration.calibrate) return scales;  // the detectors' calibration only
    const double median = cal.median_td_std;
    params.a = sw.calibration.a * median;
    params.d = sw.calibration.d * median;
    params.scale_off = cal.off;
    params.scale_on = cal.on;
    params.normal_failure = 1.0 - cal.greedy_success;
    scales.mu_range = sw.calibration.mu_range * median;
    scales.sigma_max = sw.calibration.sigma_range * median;
    summary.sections["calibration"].update({{"a", params.a}, {"d", params.d}, {"mu_range", scales.mu_range},
                                   {"sigma_max", scales.sigma_max}});
    return scales;
  }

  static json calibration_json(const LlpCalibration& cal) {
    json j{{"episodes", cal.episodes}, {"median_td_std", cal.median_td_std}, {"greedy_success", cal.greedy_success}};
    for (const auto& [mode, t] : {std::pair{"off", &cal.off}, std::pair{"on", &cal.on}})
      j["td_scale_" + std::string(mode)] = {{"mean_median", t->mean_median}, {"mean_spread", t->mean_spread},
                                            {"std_median", t->std_median}, {"std_spread", t->std_spread}};
    return j;
  }

  bool needs_td_scales() const { return settings_.switch_.scaled; }

  // The switch port for switch.mode; `learned` receives the learned switches (to be saved).
  InProcessSwitches make_switches(const std::string& mode, std::vector<std::unique_ptr<LearningSwitch>> hlps,
                                  const SwitchParams& params, const SwitchScales& scales,
                                  std::vector<LearningSwitch*>& learned) {
    const auto units = switch_units(config_, names_);
    std::vector<std::unique_ptr<learning_switch::SwitchPolicy>> policies;
    for (size_t u = 0; u < units.size(); ++u) {
      if (mode == "learned") {
        learned.push_back(hlps[u].get());
        policies.push_back(std::move(hlps[u]));
      } else if (mode == "threshold") {
        policies.push_back(std::make_unique<learning_switch::ThresholdSwitch>(scales.threshold, params));
      } else if (mode == "oracle") {
        policies.push_back(std::make_unique<learning_switch::OracleSwitch>(params));
      } else if (mode == "success-threshold") {
        policies.push_back(std::make_unique<learning_switch::SuccessThresholdSwitch>(
            scales.success_level, settings_.switch_.success_window, params));
      } else if (learning_switch::is_detector_mode(mode)) {
        policies.push_back(learning_switch::make_detector_switch(mode, scales.td, detector_params_from(config_), params));
      } else {
        policies.push_back(std::make_unique<learning_switch::FixedSwitch>(mode == "on", params));
      }
    }
    return InProcessSwitches(std::move(policies), agent_count(), team_combine_from(config_));
  }

  // Switch training over several LLPs: at each change the next LLP plays, and every switch takes
  // that LLP's calibration (so the scaled input and reward stay in the units of the LLP in play).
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
    plant::EnvironmentSchedule validation_schedule;
    BestSwitch best;
  };

  void switch_train(RunSummary& summary) {
    const fs::path llp = pretrained_llp(summary);
    auto agents = make_agents(setup_, names_, seed_);
    load_llp(agents, names_, llp, setup_.llp_kind());
    SwitchParams params = switch_params_from(config_);
    const SwitchScales scales = switch_scales(agents, params, summary);
    // Validation: every switch_train.validate_every episodes the frozen switch is deployed with the
    // (first) pretrained LLP on a validation schedule of its own; the best one is kept. With
    // switch_train.candidates = K > 1, K switches are trained from independent streams (the first one
    // is the run's own, which writes episodes.csv) and the best checkpoint of all of them is kept:
    // switch training is noisy, and some seeds settle on "never learn". With validate_every = 0 each
    // candidate is validated once, at its end, to choose among them.
    const int candidates = settings_.switch_train.candidates;
    const bool validating = settings_.switch_train.validation.every > 0 || candidates > 1;
    SwitchTraining t{agents,
                     training_llps(agents, llp, params, summary),
                     params,
                     scales,
                     switch_inputs_from(config_, scales.mu_range, scales.sigma_max),
                     validating,
                     validating ? make_validation_schedule(agents, summary)
                                : plant::EnvironmentSchedule::fixed(setup_.nominal, {}),
                     {}};
    if (validating && settings_.switch_train.validation.shortfall_weight > 0)
      reference_validation(t.pretrained, t.validation_schedule);
    std::vector<std::unique_ptr<LearningSwitch>> kept;  // the last candidate's switches, to be saved
    for (int k = 0; k < candidates; ++k) kept = train_candidate(k, t, summary);
    std::vector<LearningSwitch*> learned;
    for (auto& sw : kept) learned.push_back(sw.get());
    if (!t.best.weights.empty()) keep_best_switch(t, learned, summary);
    if (!learned.empty())
      facl::write_policy_file(request_.out / "policies" / "hlp.tdp", hlp_file(learned, switch_units(config_, names_), params, setup_.hlp_kind()));
  }

  // The weights and calibration of the pretrained LLP `llp` (`agents`), then of every other --llp.
  TrainingLlps training_llps(const std::vector<controllers::LlpAgent>& agents, const fs::path& llp,
                             const SwitchParams& params, RunSummary& summary) {
    TrainingLlps llps{std::vector<InProcessAgents::Weights>(1), {{params.a, params.d, params.scale_off, params.scale_on}}};
    for (const auto& a : agents) llps.weights[0].emplace_back(a.policy().actor(), a.policy().critic());
    if (request_.more_llps.empty()) return llps;
    if (!settings_.switch_train.reset_llp || !settings_.switch_.calibration.calibrate)
      throw ConfigError("config: switch training over several --llp needs switch_train.reset_llp=true and "
                        "switch.calibrate=true");
    json list = json::array({llp.string()});
    for (const auto& path : request_.more_llps) {
      auto other = make_agents(setup_, names_, seed_);
      load_llp(other, names_, path, setup_.llp_kind());
      llps.weights.emplace_back();
      for (auto& a : other) llps.weights.back().emplace_back(a.policy().actor(), a.policy().critic());
      const LlpCalibration cal = calibrate_llp(setup_, other, config_);
      llps.calibrations.push_back({settings_.switch_.calibration.a * cal.median_td_std,
                                   settings_.switch_.calibration.d * cal.median_td_std, cal.off, cal.on});
      list.push_back(path.string());
    }
    summary.sections["llps"] = list;
    return llps;
  }

  // Trains candidate k (0: the run's own, on the main schedule; others: from their own streams and
  // schedule), validating it on the way; returns copies of its switches.
  std::vector<std::unique_ptr<LearningSwitch>> train_candidate(int k, SwitchTraining& t, RunSummary& summary) {
    const std::uint64_t seed = k == 0 ? seed_ : facl::stream_seed(seed_, fmt::format("candidate/{}", k));
    auto trained = t.pretrained;
    if (k > 0) {  // the pretrained weights, with this candidate's own exploration streams
      trained = make_agents(setup_, names_, seed);
      for (size_t a = 0; a < trained.size(); ++a)
        trained[a].reset_weights(t.pretrained[a].policy().actor(), t.pretrained[a].policy().critic());
    }
    std::vector<std::unique_ptr<LearningSwitch>> hlps;
    for (const auto& u : switch_units(config_, names_))
      hlps.push_back(std::make_unique<LearningSwitch>(facl::RuleBase(t.inputs), t.params, facl::make_rng(seed, "hlp/" + u), true));
    std::vector<LearningSwitch*> learned;
    InProcessSwitches switches = make_switches(config_.choice("switch.mode"), std::move(hlps), t.params, t.scales, learned);
    InProcessAgents agent_port(trained, game_.observation_size());
    if (settings_.switch_train.reset_llp)
      agent_port.reset_at_changes(t.llps.weights, [&](size_t set) {
        const Calibrated& c = t.llps.calibrations[set];
        for (auto* sw : learned) sw->set_calibration(c.a, c.d, c.off, c.on);
      });
    const int every = settings_.switch_train.validation.every;
    auto validate = [&](int e) {
      if (t.validating && !learned.empty() && ((every > 0 && e % every == 0) || e == episodes()))
        validate_checkpoint(k, e, learned, t);
    };
    if (k == 0) {
      play_main(&trained, agent_port, switches, main_schedule(), summary, validate);
    } else {
      Config other = config_;
      other.set("seed", std::to_string(seed % 9000000000000000000ULL), "switch_train.candidates");
      const auto schedule = make_schedule(setup_, other, "random", episodes(), settings_.switch_train.change_every);
      plant::EpisodeDriver driver(game_, schedule, agent_port, switches, facl::stream_seed(seed, "plant"));
      Progress progress(fmt::format("{} (candidate {})", request_.experiment, k + 1), episodes(), names_, request_.quiet);
      play(driver, episodes(), nullptr, nullptr, &progress, validate);
    }
    // The switches of the last candidate hold the best weights in the end (their other state is
    // the same for every candidate).
    std::vector<std::unique_ptr<LearningSwitch>> copies;
    for (auto* sw : learned) copies.push_back(std::make_unique<LearningSwitch>(*sw));
    return copies;
  }

  // Deploys the frozen switches of candidate k after episode e on the validation schedule; keeps
  // their weights when they score best so far.
  void validate_checkpoint(int k, int e, const std::vector<LearningSwitch*>& learned, SwitchTraining& t) {
    const ValidationSettings& validation = settings_.switch_train.validation;
    const Validation v = validation_run(t.pretrained, learned, t.validation_schedule, [&](LearningSwitch& copy) {
      const Calibrated& c = t.llps.calibrations[0];  // the LLP validated with
      copy.set_calibration(c.a, c.d, c.off, c.on);
    });
    const double score = v.success - validation.learning_cost * v.learning + validation.reaction_weight * v.reaction -
                         validation.shortfall_weight * v.shortfall;
    t.best.validations.push_back({{"candidate", k}, {"episode", e}, {"success", v.success},
                                  {"learning_fraction", v.learning}, {"reaction", v.reaction},
                                  {"shortfall", v.shortfall}, {"collapses", v.collapses}, {"score", score}});
    if (!(score >= t.best.score)) return;  // ties go to the later checkpoint
    t.best.score = score;
    t.best.episode = e;
    t.best.candidate = k;
    t.best.weights.clear();
    for (const auto* sw : learned) t.best.weights.emplace_back(sw->policy().actor(), sw->policy().critic());
  }

  // Puts the best validated weights, with the first LLP's calibration, into `learned`.
  void keep_best_switch(const SwitchTraining& t, const std::vector<LearningSwitch*>& learned, RunSummary& summary) {
    const Calibrated& c = t.llps.calibrations[0];
    for (size_t u = 0; u < learned.size(); ++u) {
      learned[u]->policy().actor() = t.best.weights[u].first;
      learned[u]->policy().critic() = t.best.weights[u].second;
      learned[u]->set_calibration(c.a, c.d, c.off, c.on);
    }
    summary.sections["validation"] = {{"every", settings_.switch_train.validation.every},
                                      {"candidates", settings_.switch_train.candidates},
                                      {"kept_candidate", t.best.candidate},
                                      {"kept_episode", t.best.episode},
                                      {"kept_score", t.best.score},
                                      {"list", t.best.validations}};
  }

  // The validation schedule: random changes every switch_train.validation_change_every episodes,
  // or with switch_train.validation_screen, changes screened against the pretrained LLP. Random
  // changes rarely break a policy, so scores on them tie near 1 and cannot rank switches; a screened
  // schedule alternates environments that break the LLP (greedy success below EvaluationCriteria::breaking over
  // switch_train.screen_episodes) with ones that do not, starting from the nominal one, so that a
  // switch scores by reacting to breaking changes and by staying off through the others.
  plant::EnvironmentSchedule make_validation_schedule(const std::vector<controllers::LlpAgent>& pretrained,
                                                      RunSummary& summary) {
    const ValidationSettings& validation = settings_.switch_train.validation;
    const int episodes = validation.episodes;
    const int every = validation.change_every;
    validation_breaking_.clear();
    if (!validation.screen)
      return plant::EnvironmentSchedule::random(setup_.nominal, every, setup_.random_ranges,
                                                facl::stream_seed(seed_, "validation/schedule"), episodes);
    const int changes = (episodes - 1) / every;
    const int wanted_breaking = (changes + 1) / 2, wanted_fine = changes / 2;
    const int screen = validation.screen_episodes;
    const int candidates = 20 * std::max(1, changes);
    const auto drawn = plant::EnvironmentSchedule::random(setup_.nominal, 1, setup_.random_ranges,
                                                          facl::stream_seed(seed_, "validation/screen"), candidates + 1);
    std::vector<plant::EnvChange> breaking, fine;
    int screened = 0;
    for (const auto& c : drawn.changes()) {
      if (static_cast<int>(breaking.size()) >= wanted_breaking && static_cast<int>(fine.size()) >= wanted_fine) break;
      auto agents = pretrained;
      const double success = greedy_success(agents, drawn.at(c.episode), screen, "validation/screen_plant");
      ++screened;
      auto& list = success < kCriteria.breaking ? breaking : fine;
      if (static_cast<int>(list.size()) < (&list == &breaking ? wanted_breaking : wanted_fine)) list.push_back(c);
    }
    std::vector<plant::EnvChange> schedule;
    size_t b = 0, f = 0;
    for (int k = 1; k <= changes; ++k) {  // odd changes break the LLP, even ones do not (while they last)
      auto* from = (k % 2 == 1 && b < breaking.size()) || f >= fine.size() ? &breaking : &fine;
      size_t& i = from == &breaking ? b : f;
      if (i >= from->size()) break;
      schedule.push_back({1 + k * every, (*from)[i++].set});
      validation_breaking_.push_back(from == &breaking);
    }
    summary.sections["validation_screen"] = {{"screened", screened}, {"breaking", b}, {"not_breaking", f}};
    return plant::EnvironmentSchedule::fixed(setup_.nominal, std::move(schedule));
  }

  // Deploys frozen copies of `learned` with fresh copies of the pretrained agents on the validation
  // schedule; returns the team's success and the fraction of episodes with learning on.
  struct Validation {
    double success, learning;  // the team's success and learning fraction
    double reaction;  // breaking changes (screened) reacted to within kCriteria.reaction_episodes; 1 with none
    double shortfall = 0;  // mean over segments of max(0, better of off's and on's tail - this tail)
    int collapses = 0;     // segments whose tail is below both by more than kCriteria.margin
  };
  // Plays the pretrained agents on the validation schedule with `switches`; the same plant stream
  // for every switch, so that `off`, `on` and each checkpoint meet the same episodes.
  History play_validation(const std::vector<controllers::LlpAgent>& pretrained,
                          const plant::EnvironmentSchedule& schedule, InProcessSwitches& switches) {
    auto agents = pretrained;
    InProcessAgents port(agents, game_.observation_size());
    plant::EpisodeDriver driver(game_, schedule, port, switches, facl::stream_seed(seed_, "validation/plant"));
    History history(names_.size());
    play(driver, settings_.switch_train.validation.episodes, nullptr, &history, nullptr);
    return history;
  }
  std::vector<SegmentView> validation_segments(const plant::EnvironmentSchedule& schedule, const History& h) {
    return segments_of(change_summary(schedule, h, names_, settings_.switch_train.validation.episodes));
  }
  // The tails of `off` and `on` on the validation schedule, which a checkpoint's segments are judged
  // against (switch_train.validation_shortfall_weight).
  void reference_validation(const std::vector<controllers::LlpAgent>& pretrained,
                            const plant::EnvironmentSchedule& schedule) {
    const SwitchParams params = switch_params_from(config_);
    for (const bool on : {false, true}) {
      std::vector<std::unique_ptr<learning_switch::SwitchPolicy>> fixed;
      for (size_t u = 0; u < switch_units(config_, names_).size(); ++u)
        fixed.push_back(std::make_unique<learning_switch::FixedSwitch>(on, params));
      InProcessSwitches switches(std::move(fixed), agent_count(), team_combine_from(config_));
      (on ? validation_on_ : validation_off_) = validation_segments(schedule, play_validation(pretrained, schedule, switches));
    }
  }
  Validation validation_run(const std::vector<controllers::LlpAgent>& pretrained,
                                           const std::vector<LearningSwitch*>& learned,
                                           const plant::EnvironmentSchedule& schedule,
                                           const std::function<void(LearningSwitch&)>& prepare) {
    std::vector<std::unique_ptr<learning_switch::SwitchPolicy>> frozen;
    for (const auto* s : learned) {
      auto copy = std::make_unique<LearningSwitch>(*s);
      copy->set_training(false);
      prepare(*copy);
      frozen.push_back(std::move(copy));
    }
    InProcessSwitches switches(std::move(frozen), agent_count(), team_combine_from(config_));
    const int episodes = settings_.switch_train.validation.episodes;
    const History history = play_validation(pretrained, schedule, switches);
    const TeamSummary team = team_summary(history);
    double shortfall = 0;
    int collapses = 0;
    if (!validation_off_.empty()) {
      const auto mine = validation_segments(schedule, history);
      const size_t n = std::min({mine.size(), validation_off_.size(), validation_on_.size()});
      for (size_t i = 0; i < n; ++i) {
        shortfall += std::max(0.0, std::max(validation_off_[i].tail, validation_on_[i].tail) - mine[i].tail);
        collapses += judge_segment(mine[i], validation_off_[i], validation_on_[i]).collapse;
      }
      if (n > 0) shortfall /= static_cast<double>(n);
    }
    // Reaction: in each breaking segment where the team fails, learning on at most
    // kCriteria.reaction_episodes episodes after the first failure.
    int broken = 0, reacted = 0;
    const auto& changes = schedule.changes();
    for (size_t c = 0; c < changes.size() && c < validation_breaking_.size(); ++c) {
      if (!validation_breaking_[c]) continue;
      const int begin = changes[c].episode;
      const int end = c + 1 < changes.size() ? changes[c + 1].episode - 1 : episodes;
      std::optional<int> failure, learning;
      for (int e = begin; e <= std::min(end, episodes); ++e) {
        const size_t i = static_cast<size_t>(e - 1);
        bool all = true, any = false;
        for (size_t a = 0; a < names_.size(); ++a) {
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
            broken ? static_cast<double>(reacted) / broken : 1.0, shortfall, collapses};
  }

  void deploy(RunSummary& summary) {
    if (request_.remote_agents && request_.remote_switches) {
      const auto schedule = main_schedule();
      play_main(nullptr, *request_.remote_agents, *request_.remote_switches, schedule, summary);
      return;
    }
    const fs::path llp = pretrained_llp(summary);
    auto agents = make_agents(setup_, names_, seed_);
    load_llp(agents, names_, llp, setup_.llp_kind());
    InProcessAgents agent_port(agents, game_.observation_size());
    SwitchParams params = switch_params_from(config_);
    const std::string& mode = config_.choice("switch.mode");
    std::vector<std::unique_ptr<LearningSwitch>> hlps;
    if (mode == "learned") {
      hlps = load_hlp(trained_hlp(summary, llp), switch_units(config_, names_), params, seed_, false, setup_.hlp_kind());
      // A scaled switch reads the statistics in units of the LLP it runs with, which need not be the
      // one it was trained with.
      if (needs_td_scales()) {  // calibrate is on (experiment_settings)
        const LlpCalibration cal = calibrate_llp(setup_, agents, config_);
        for (auto& h : hlps) h->set_calibration(params.a, params.d, cal.off, cal.on);
        params.scale_off = cal.off;
        params.scale_on = cal.on;
        summary.sections["calibration"] = calibration_json(cal);
      }
    }
    // The threshold baseline's absolute level; the detectors calibrate on the LLP.
    const SwitchScales scales = learning_switch::is_detector_mode(mode) || mode == "success-threshold"
                                    ? switch_scales(agents, params, summary)
                                    : SwitchScales{0, 0, settings_.switch_.threshold};
    std::vector<LearningSwitch*> learned;
    InProcessSwitches switches = make_switches(mode, std::move(hlps), params, scales, learned);
    const auto schedule = main_schedule();
    Extra extra;
    extra.save = [&](facl::Checkpoint& c) {
      facl::StateWriter w;
      switches.save_state(w);
      c.add("switches", w.bytes());
    };
    extra.load = [&](const facl::Checkpoint& c, const std::string& source) {
      facl::StateReader r(c.section("switches", source), source + " (switches)");
      switches.load_state(r);
      r.expect_end();
    };
    play_main(&agents, agent_port, switches, schedule, summary, {}, extra);
    if (!learned.empty())
      facl::write_policy_file(request_.out / "policies" / "hlp.tdp", hlp_file(learned, switch_units(config_, names_), params, setup_.hlp_kind()));
  }

  const RunRequest& request_;
  Experiment kind_;
  Config config_;
  ExperimentSettings settings_;
  std::uint64_t seed_;
  GameSetup setup_;
  plant::Game& game_;
  std::vector<std::string> names_;
  std::vector<std::string> env_names_;
  std::function<void()> after_episode_done_;  // runs after the last episode, before the policies are saved
  std::vector<SegmentView> validation_off_, validation_on_;  // reference tails (reference_validation)
  std::vector<bool> validation_breaking_;  // per change of the screened validation schedule
};

}  // namespace

void run_experiment(const RunRequest& request) {
  episodes_key(request.experiment);  // refuses an unknown experiment before anything is written
  if ((request.remote_agents || request.remote_switches) && parse_experiment(request.experiment).stage != Stage::kDeploy)
    throw std::invalid_argument("only a *-deploy experiment runs with remote agents and switches");
  if (request.config.game() != game_of_experiment(request.experiment))
    throw std::invalid_argument("the configuration is for the " + request.config.game() + ", the experiment '" +
                                request.experiment + "' for the " + game_of_experiment(request.experiment));
  ExperimentRun(request).run();
}

}  // namespace tdswitch::app
