#include "deploy/dds_ports.hpp"

#include <sys/prctl.h>
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "deploy/plant_checks.hpp"
#include "facl/interrupted.hpp"
#include "messages/role.hpp"
#include "runtime/fixed_rate_loop.hpp"

namespace tdswitch::deploy {

// The ports are the DDS side of the driver: they use the middleware throughout.
using namespace tdswitch::runtime;

namespace {

using std::chrono::nanoseconds;
constexpr nanoseconds kResendAfter = std::chrono::milliseconds(100);
constexpr nanoseconds kSlice = std::chrono::milliseconds(100);

double seconds(nanoseconds d) { return std::chrono::duration<double>(d).count(); }

int index_of(const std::vector<std::string>& names, const char* name) {
  if (name == nullptr) return -1;
  for (size_t i = 0; i < names.size(); ++i)
    if (std::strcmp(names[i].c_str(), name) == 0) return static_cast<int>(i);
  return -1;
}

// The roles of `roles` (per agent) whose agent is still `pending` (all if null), each once.
std::vector<std::string> unique_roles(const std::vector<std::string>& roles, const std::vector<std::uint8_t>* pending) {
  std::vector<std::string> out;
  for (size_t a = 0; a < roles.size(); ++a)
    if ((pending == nullptr || (*pending)[a]) && std::find(out.begin(), out.end(), roles[a]) == out.end())
      out.push_back(roles[a]);
  return out;
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

void sleep_until_ns(std::int64_t t) {
  timespec ts{static_cast<time_t>(t / 1000000000), static_cast<long>(t % 1000000000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

// A reader profile deeper than the documented keep-last 1 (history is not request-offered, so it
// still matches): a burst of bad samples on an agent's instance must not push out its valid one.
Qos deep(TopicKind kind, Pacing pacing, nanoseconds period, std::int32_t depth) {
  QosProfile p = topic_profile(kind, pacing, period);
  p.depth = std::max(p.depth, depth);
  return make_qos(p);
}

Pacing step_qos(const PlantLinkOptions& o) { return step_qos_pacing(o.pacing, o.deadline_qos); }

}  // namespace

PlantLink::PlantLink(const Participant& participant, DiscoveryBarrier& barrier, PlantLinkOptions options)
    : options_(std::move(options)),
      barrier_(barrier),
      publisher_(participant, partition_qos(options_.run)),
      subscriber_(participant, partition_qos(options_.run)),
      start_topic_(make_topic<tdswitch_msg_EpisodeStart>(participant)),
      observation_topic_(make_topic<tdswitch_msg_AgentObservation>(participant, step_qos(options_), options_.period)),
      command_topic_(make_topic<tdswitch_msg_AgentCommand>(participant, step_qos(options_), options_.period)),
      report_topic_(make_topic<tdswitch_msg_EpisodeReport>(participant)),
      decision_topic_(make_topic<tdswitch_msg_SwitchDecision>(participant)),
      result_topic_(make_topic<tdswitch_msg_EpisodeResult>(participant)),
      start_writer_(make_writer(publisher_, start_topic_)),
      result_writer_(make_writer(publisher_, result_topic_)),
      decision_reader_(subscriber_, decision_topic_, deep(TopicKind::kSwitchDecision, Pacing::kLockstep, {}, 8)),
      commands_(participant),
      reports_(participant),
      decisions_(participant),
      wake_plant_(participant),
      driver_(participant),
      gate_(barrier) {
  for (const auto& a : options_.agents) {
    controller_roles_.push_back(msg::Role::controller(a).to_string());
    const bool team = options_.units.size() == 1 && options_.units[0] == "team";
    switch_roles_.push_back(msg::Role::switch_unit(team ? std::string("team") : a).to_string());
  }
  for (const auto& a : options_.agents) peer_roles_.push_back(msg::Role::controller(a).to_string());
  for (const auto& u : options_.units) peer_roles_.push_back(msg::Role::switch_unit(u).to_string());
  for (const auto& agent : options_.agents) {
    agent_readers_.push_back(
        std::make_unique<AgentReaders>(participant, options_, agent, observation_topic_, command_topic_, report_topic_));
    commands_.attach(agent_readers_.back()->commands, 1);
    reports_.attach(agent_readers_.back()->reports, 1);
  }
  decisions_.attach(decision_reader_, 1);
  driver_.attach(wake_plant_, 1);
  if (options_.pacing == Pacing::kRealtime) {
    // Tight timer wake-ups (docs/middleware-notes.md 4). mlockall was tried and made p99 lateness worse here.
    ::prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  }
}

PlantLink::AgentReaders::AgentReaders(const Participant& participant, const PlantLinkOptions& o, const std::string& agent,
                                      const Topic<tdswitch_msg_AgentObservation>& observations_topic,
                                      const Topic<tdswitch_msg_AgentCommand>& commands_topic,
                                      const Topic<tdswitch_msg_EpisodeReport>& reports_topic)
    : publisher(participant, agent_partition_qos(o.run, agent)),
      subscriber(participant, agent_partition_qos(o.run, agent)),
      observations(make_writer(publisher, observations_topic, step_qos(o), o.period)),
      commands(subscriber, commands_topic, deep(TopicKind::kAgentCommand, step_qos(o), o.period, 32)),
      reports(make_reader(subscriber, reports_topic)) {}

bool PlantLink::wait_matched(nanoseconds timeout) {
  const auto n = static_cast<std::uint32_t>(options_.agents.size());
  const auto u = static_cast<std::uint32_t>(options_.units.size());
  const auto end = std::chrono::steady_clock::now() + timeout;
  auto left = [&] { return std::max(nanoseconds(0), end - std::chrono::steady_clock::now()); };
  if (!start_writer_.wait_for_readers(n, left())) return false;
  for (const auto& r : agent_readers_)
    if (!r->observations.wait_for_readers(1, left()) || !r->commands.wait_for_writers(1, left()) || !r->reports.wait_for_writers(1, left())) return false;
  return decision_reader_.wait_for_writers(u, left());
}

std::string PlantLink::lost_roles(const std::vector<std::string>& roles) {
  barrier_.update();
  return joined(barrier_.missing(roles));
}

void PlantLink::drop_early() {
  DropCounters& d = counters_.drops;
  for (size_t from = 0; from < agent_readers_.size(); ++from) {
    auto& reader = agent_readers_[from]->reports;
    if (!reader.has_samples()) continue;
    reader.take_each([&](const tdswitch_msg_EpisodeReport& r, const dds_sample_info_t& info) {
      const int a = index_of(options_.agents, r.agent);
      if (a != static_cast<int>(from)) ++d.unknown_agent;
      else if (!gate_.accept(reader.handle(), info.publication_handle, controller_roles_[a], d)) return;
      else if (!same_run(r.run, options_.run)) ++d.wrong_run;
      else if (r.episode >= episode_) ++d.future;  // the plant has not finished that episode
      else ++d.stale;
    });
  }
  if (decision_reader_.has_samples())
    decision_reader_.take_each([&](const tdswitch_msg_SwitchDecision& s, const dds_sample_info_t& info) {
      const int a = index_of(options_.agents, s.agent);
      if (a < 0) ++d.unknown_agent;
      else if (!gate_.accept(decision_reader_.handle(), info.publication_handle, switch_roles_[a], d)) return;
      else if (!same_run(s.run, options_.run)) ++d.wrong_run;
      else if (s.episode > decided_) ++d.future;  // before the episode it follows has ended
      else ++d.stale;
    });
}

void PlantLink::to_plant_thread() {
  if (fiber_ != nullptr && fiber_on_receive_thread_) fiber_->suspend(DriverFiber::Request::kMain);
}

void PlantLink::check_tick(int episode, int step) {
  if (commands_.shutdown_requested()) throw facl::Interrupted("interrupted");
  const std::string lost = lost_roles(peer_roles_);
  if (!lost.empty())
    throw std::runtime_error("lost participant " + lost + " (dead, or stalled longer than its lease) (run " +
                             options_.run + ", episode " + std::to_string(episode) + ", step " + std::to_string(step) +
                             ")");
}

void PlantLink::await_all(runtime::WaitSet& waitset, nanoseconds timeout, int episode, const char* what,
                          const std::vector<std::uint8_t>& pending, const std::vector<std::string>& roles,
                          const std::function<bool()>& take, const std::function<bool()>& arrived) {
  const auto where = [&] { return " (run " + options_.run + ", episode " + std::to_string(episode) + ")"; };
  const auto start = std::chrono::steady_clock::now();
  while (!take()) {
    const nanoseconds waited = std::chrono::steady_clock::now() - start;
    if (waited >= timeout) {
      const std::string lost = lost_roles(unique_roles(roles, nullptr));
      throw std::runtime_error((lost.empty() ? std::string("no ") + what + " from " + joined(unique_roles(roles, &pending))
                                             : "lost participant " + lost) +
                               where());
    }
    const auto w = waitset.wait(std::min(kSlice, timeout - waited));
    if (w.shutdown) throw facl::Interrupted("interrupted");
    if (w.timed_out()) {
      // Only a peer still owed counts: one that has answered the run's last episode may leave. And
      // what arrived since the wait timed out is taken first: a peer leaves once its answer is
      // acknowledged, which can be before this thread has seen it.
      const std::string lost = lost_roles(unique_roles(roles, &pending));
      if (!lost.empty() && !arrived()) throw std::runtime_error("lost participant " + lost + where());
    }
  }
}

// ---- agents -------------------------------------------------------------------------------------

DdsAgentPort::DdsAgentPort(PlantLink& link)
    : link_(link), pending_(link.options_.agents.size()), held_(link.options_.agents.size(), 0.0) {
  for (const auto& a : link.options_.agents) roles_.push_back(msg::Role::controller(a).to_string());
}

void DdsAgentPort::start_episode(const plant::EpisodeStart& start) {
  link_.to_plant_thread();
  const auto& o = link_.options_;
  std::vector<tdswitch_msg_NamedValue> env;
  for (const auto& [name, value] : start.environment->values())
    env.push_back({const_cast<char*>(name.c_str()), value});
  std::vector<tdswitch_msg_AgentLearning> learning;
  for (size_t a = 0; a < o.agents.size(); ++a)
    learning.push_back({const_cast<char*>(o.agents[a].c_str()), start.learning[a] != 0});
  link_.episode_ = start.episode;
  last_step_ = 0;
  tdswitch_msg_EpisodeStart s{};
  s.run = const_cast<char*>(o.run.c_str());
  s.episode = start.episode;
  s.environment = {static_cast<std::uint32_t>(env.size()), static_cast<std::uint32_t>(env.size()), env.data(), false};
  s.environment_changed = start.environment_changed;
  s.learning = {static_cast<std::uint32_t>(learning.size()), static_cast<std::uint32_t>(learning.size()),
                learning.data(), false};
  link_.start_writer_.write(s);
}

void DdsAgentPort::publish_observations(const plant::StepMessage& m, bool only_pending) {
  const auto& o = link_.options_;
  const size_t k = static_cast<size_t>(o.observation_size);
  tdswitch_msg_AgentObservation s{};
  s.run = const_cast<char*>(o.run.c_str());
  s.episode = m.episode;
  s.step = m.step;
  s.status = static_cast<tdswitch_msg_StepStatus>(m.status);
  for (size_t a = 0; a < o.agents.size(); ++a) {
    if (only_pending && !pending_[a]) continue;
    s.agent = const_cast<char*>(o.agents[a].c_str());
    s.observation = {static_cast<std::uint32_t>(k), static_cast<std::uint32_t>(k),
                     const_cast<double*>(m.observations.data() + a * k), false};
    s.reward = m.rewards[a];
    link_.agent_readers_[a]->observations.write(s);
  }
}

// One step of the driver: in real time, wait for the step's period; send the observations; wait
// for every command (lockstep: until the step timeout; real time: until the deadline, holding the
// last action of a late controller). Hot path: no allocation, no copy of the step.
void DdsAgentPort::exchange(const plant::StepMessage& m, std::span<double> actions) {
  auto& c = link_.counters_;
  // The clock starts once every controller answered the run's first observation (a lockstep
  // handshake: the first sample after matching may take a while, and it is not a deadline miss).
  const bool realtime = link_.options_.pacing == Pacing::kRealtime && c.steps > 0;
  __atomic_add_fetch(&c.steps, 1, __ATOMIC_RELAXED);  // LoopStats reads it from its thread
  const std::int64_t deadline = realtime ? wait_for_period() : 0;
  link_.drop_early();
  last_step_ = m.step;
  std::fill(pending_.begin(), pending_.end(), 1);
  left_ = pending_.size();
  if (link_.fiber_ != nullptr) {
    exchange_on_fiber(m, actions);
    return;
  }
  if (!realtime) {
    publish_observations(m, false);
    await_commands(m, actions);
    return;
  }
  // Before the write: on one CPU a controller may answer before the write returns.
  const std::int64_t sent = monotonic_now_ns();
  publish_observations(m, false);
  await_commands_until(m, actions, deadline, sent);
  note_round_trip(m, sent);
}

std::int64_t DdsAgentPort::wait_for_period() {
  // Absolute deadlines; an overrun skips the periods it covered instead of catching up.
  const std::int64_t period = link_.options_.period.count();
  const std::int64_t now = monotonic_now_ns();
  link_.ticks_.ready(now);
  if (next_deadline_ns_ == 0) next_deadline_ns_ = now;
  if (now > next_deadline_ns_ + period) {
    const std::int64_t skipped = (now - next_deadline_ns_) / period;
    __atomic_add_fetch(&link_.counters_.missed_periods, static_cast<std::uint64_t>(skipped), __ATOMIC_RELAXED);
    link_.ticks_.miss({runtime::LoopMiss::Kind::kPeriod, now, now - next_deadline_ns_});
    next_deadline_ns_ += skipped * period;
  }
  sleep_until_ns(next_deadline_ns_);
  const std::int64_t wakeup = monotonic_now_ns();
  link_.ticks_.tick(wakeup, next_deadline_ns_);
  next_deadline_ns_ += period;
  // The command is due one period after its observation went out: a controller always has a
  // whole period. A late wake-up of the plant itself shows as lateness (and, beyond a period, as
  // missed periods), not as the controller's miss.
  return wakeup + period;
}

void DdsAgentPort::exchange_on_fiber(const plant::StepMessage& m, std::span<double> actions) {
  // Listener delivery: the commands are taken by on_commands (or by run_fiber, if they were in
  // before the fiber suspended), which resumes the fiber once all are.
  message_ = &m;
  actions_ = actions;
  publish_observations(m, false);
  link_.fiber_->suspend(DriverFiber::Request::kCommands);
  if (!failure_.empty()) throw std::runtime_error(failure_);
}

void DdsAgentPort::await_commands(const plant::StepMessage& m, std::span<double> actions) {
  const auto& o = link_.options_;
  const auto start = std::chrono::steady_clock::now();
  auto last_send = start;
  while (!take_commands(m, actions)) {
    const auto now = std::chrono::steady_clock::now();
    const nanoseconds waited = now - start;
    if (waited >= o.step_timeout) throw std::runtime_error(step_timeout_error(m));
    if (now - last_send >= kResendAfter) {
      const std::string lost = link_.lost_roles(roles_);
      if (!lost.empty())
        throw std::runtime_error("lost participant " + lost + " (run " + o.run + ", episode " +
                                 std::to_string(m.episode) + ", step " + std::to_string(m.step) + ")");
      publish_observations(m, true);
      ++link_.counters_.resent;
      last_send = now;
    }
    const auto w = link_.commands_.wait(std::min(kResendAfter, o.step_timeout - waited));
    if (w.shutdown) throw facl::Interrupted("interrupted");
  }
}

void DdsAgentPort::await_commands_until(const plant::StepMessage& m, std::span<double> actions, std::int64_t deadline,
                                        std::int64_t sent) {
  while (!take_commands(m, actions)) {
    const std::int64_t t = monotonic_now_ns();
    if (t >= deadline) {
      link_.ticks_.miss({runtime::LoopMiss::Kind::kDeadline, deadline, deadline - sent});
      hold_missing_commands(m, actions);
      return;
    }
    if (link_.commands_.wait(nanoseconds(deadline - t)).shutdown) throw facl::Interrupted("interrupted");
  }
}

void DdsAgentPort::hold_missing_commands(const plant::StepMessage& m, std::span<double> actions) {
  auto& c = link_.counters_;
  for (size_t a = 0; a < pending_.size(); ++a)
    if (pending_[a]) {
      actions[a] = held_[a];
      if (__atomic_add_fetch(&c.deadline_misses, 1, __ATOMIC_RELAXED) <= 10 && std::getenv("TDSWITCH_DEBUG_MISSES"))
        std::fprintf(stderr, "deadline miss: %s episode %d step %d\n", link_.options_.agents[a].c_str(), m.episode,
                     m.step);
    }
}

void DdsAgentPort::note_round_trip(const plant::StepMessage& m, std::int64_t sent) {
  const std::int64_t done = monotonic_now_ns();
  link_.ticks_.round_trip(sent, done);
  if (done - sent > 2'000'000 && std::getenv("TDSWITCH_DEBUG_MISSES"))
    std::fprintf(stderr, "slow round trip: %.2f ms, episode %d step %d\n", (done - sent) / 1e6, m.episode, m.step);
  // After the round trip, outside what it measures; not after an episode's last step, whose
  // answer may be a node's last word (it ends once it has reported the run's last episode).
  if (!msg::episode_over(m.status)) link_.check_tick(m.episode, m.step);
}

bool DdsAgentPort::take_commands(const plant::StepMessage& m, std::span<double> actions) {
  const auto& o = link_.options_;
  auto& c = link_.counters_;
  for (size_t from = 0; from < link_.agent_readers_.size(); ++from) {
    auto& reader = link_.agent_readers_[from]->commands;
    reader.take_each([&](const tdswitch_msg_AgentCommand& cmd, const dds_sample_info_t& info) {
      DropCounters& d = c.drops;
      const int a = index_of(o.agents, cmd.agent);
      if (a != static_cast<int>(from)) {  // unknown, or another agent's key in this agent's partition
        ++d.unknown_agent;
        return;
      }
      if (!link_.gate_.accept(reader.handle(), info.publication_handle, roles_[a], d)) return;
      const Expected e{o.run, m.episode, m.step, pending_[a] == 0};
      if (!count(d, check_command(e, cmd.run, cmd.episode, cmd.step, cmd.action, o.action_min, o.action_max))) return;
      actions[a] = cmd.action;
      held_[a] = cmd.action;
      pending_[a] = 0;
      --left_;
    });
  }
  return left_ == 0;
}

std::string DdsAgentPort::step_timeout_error(const plant::StepMessage& m) {
  const auto& o = link_.options_;
  const std::string who = joined(unique_roles(roles_, &pending_));
  const std::string lost = link_.lost_roles(roles_);
  // A silent peer, named with its topic: matched but nothing valid came (a stall, or samples this
  // side cannot take), or matched no more (docs/protocol.md, "What does not match").
  std::string silent;
  if (lost.empty())
    for (size_t a = 0; a < pending_.size(); ++a)
      if (pending_[a])
        silent += std::string("; topic tdswitch_AgentCommand: ") +
                  (link_.agent_readers_[a]->commands.matched_writers() > 0
                       ? "the writer of " + roles_[a] + " is matched but sent nothing valid"
                       : roles_[a] + " has no matched writer");
  return (lost.empty() ? "no valid command from " + who : "lost participant " + lost) + " within " +
         std::to_string(seconds(o.step_timeout)).substr(0, 4) + " s" +
         (lost.empty() ? ": participant lost or stalled" : "") + " (run " + o.run + ", episode " +
         std::to_string(m.episode) + ", step " + std::to_string(m.step) + ")" + silent;
}

// ---- listener delivery --------------------------------------------------------------------------

void DdsAgentPort::drive(const std::function<void()>& body) {
  if (link_.options_.pacing != Pacing::kLockstep || !link_.options_.listener_delivery) {
    body();
    return;
  }
  DriverFiber fiber(body);
  link_.fiber_ = &fiber;
  state_ = FiberState::kRunning;
  listener_ = std::make_unique<Listener>([this] { on_commands(); });
  struct Detach {  // before the fiber and this port's fields go
    DdsAgentPort& port;
    ~Detach() {
      port.listener_->detach_all();
      port.link_.fiber_ = nullptr;
    }
  } detach{*this};
  for (const auto& r : link_.agent_readers_) listener_->attach(r->commands);

  run_fiber(false);
  for (;;) {
    std::unique_lock lock(mutex_);
    if (state_ == FiberState::kDone) break;
    std::string failure;
    if (state_ == FiberState::kAwaitingCommands) failure = supervise_step(std::chrono::steady_clock::now());
    if (state_ == FiberState::kWantsPlantThread || !failure.empty()) {
      failure_ = failure;  // exchange() throws it on this thread: the run unwinds here
      state_ = FiberState::kRunning;
      lock.unlock();
      run_fiber(false);
      continue;
    }
    lock.unlock();
    (void)link_.driver_.wait(kSlice);  // a fiber that wants this thread, a signal, or the next check
    (void)link_.wake_plant_.take();
  }
  if (fiber.error()) std::rethrow_exception(fiber.error());
}

void DdsAgentPort::run_fiber(bool on_receive_thread) {
  using Request = DriverFiber::Request;
  for (;;) {
    link_.fiber_on_receive_thread_ = on_receive_thread;
    const Request why = link_.fiber_->resume();
    if (why == Request::kMain && !on_receive_thread) continue;  // on the plant's thread already
    std::lock_guard lock(mutex_);
    if (why == Request::kCommands) {
      if (take_commands(*message_, actions_)) continue;  // all in before it suspended: play on
      awaiting_since_ = last_send_ = std::chrono::steady_clock::now();
      state_ = FiberState::kAwaitingCommands;
      return;
    }
    state_ = why == Request::kDone ? FiberState::kDone : FiberState::kWantsPlantThread;
    link_.wake_plant_.set(true);
    return;
  }
}

void DdsAgentPort::on_commands() {
  {
    std::lock_guard lock(mutex_);
    // Not waiting (the fiber runs, or the step's commands are in): what came stays in the reader
    // for the next step's take, which counts it (stale, duplicate, ...).
    if (state_ != FiberState::kAwaitingCommands || !take_commands(*message_, actions_)) return;
    state_ = FiberState::kRunning;
  }
  run_fiber(true);
}

std::string DdsAgentPort::supervise_step(std::chrono::steady_clock::time_point now) {
  if (link_.driver_.shutdown_requested()) return "interrupted";
  if (const auto error = listener_->error()) return *error;
  if (now - awaiting_since_ >= link_.options_.step_timeout) return step_timeout_error(*message_);
  if (now - last_send_ >= kResendAfter) {
    const std::string lost = link_.lost_roles(roles_);
    if (!lost.empty())
      return "lost participant " + lost + " (run " + link_.options_.run + ", episode " +
             std::to_string(message_->episode) + ", step " + std::to_string(message_->step) + ")";
    publish_observations(*message_, true);
    ++link_.counters_.resent;
    last_send_ = now;
  }
  return "";
}

void DdsAgentPort::finish_episode(int episode, std::span<facl::TdSummary> td) {
  link_.to_plant_thread();
  const auto& o = link_.options_;
  auto& c = link_.counters_;
  std::fill(pending_.begin(), pending_.end(), 1);
  size_t left = pending_.size();
  const auto take = [&] {
    for (size_t from = 0; from < link_.agent_readers_.size(); ++from) {
      auto& reader = link_.agent_readers_[from]->reports;
      reader.take_each([&](const tdswitch_msg_EpisodeReport& r, const dds_sample_info_t& info) {
        DropCounters& d = c.drops;
        const int a = index_of(o.agents, r.agent);
        if (a != static_cast<int>(from)) {
          ++d.unknown_agent;
          return;
        }
        if (!link_.gate_.accept(reader.handle(), info.publication_handle, roles_[a], d)) return;
        const Expected e{o.run, episode, 0, pending_[a] == 0};
        if (!count(d, check_report(e, r.run, r.episode, r.td_mean, r.td_std, r.td_count, r.steps, last_step_))) return;
        td[a] = {r.td_mean, r.td_std, r.td_count};
        pending_[a] = 0;
        --left;
      });
    }
    return left == 0;
  };
  const auto arrived = [&] {
    for (const auto& r : link_.agent_readers_)
      if (r->reports.has_samples()) return true;
    return false;
  };
  link_.await_all(link_.reports_, o.episode_timeout, episode, "episode report", pending_, roles_, take, arrived);
}

// ---- switches -----------------------------------------------------------------------------------

DdsSwitchPort::DdsSwitchPort(PlantLink& link) : link_(link) {}

void DdsSwitchPort::first_decisions(std::span<plant::SwitchDecision> next) {
  std::vector<double> rewards(next.size());
  wait_decisions(1, rewards, next);
}

void DdsSwitchPort::decide(const plant::SwitchInput& input, std::span<double> rewards,
                           std::span<plant::SwitchDecision> next) {
  link_.to_plant_thread();
  const auto& o = link_.options_;
  // The outcome first: a switch decides on it (and the monitor shows it).
  for (size_t a = 0; a < o.agents.size(); ++a) {
    const plant::AgentResult& r = input.results[a];
    tdswitch_msg_EpisodeResult m{};
    m.agent = const_cast<char*>(o.agents[a].c_str());
    m.run = const_cast<char*>(o.run.c_str());
    m.episode = input.episode;
    m.outcome = const_cast<char*>(input.outcome);
    m.success = r.success;
    m.success_ratio = r.success_ratio;
    m.episode_return = r.episode_return;
    m.steps = input.steps;
    m.learning_on = input.learning[a] != 0;
    m.td_mean = input.td[a].mean;
    m.td_std = input.td[a].std;
    link_.result_writer_.write(m);
  }
  wait_decisions(input.episode + 1, rewards, next);
}

void DdsSwitchPort::wait_decisions(int episode, std::span<double> rewards, std::span<plant::SwitchDecision> next) {
  link_.to_plant_thread();
  const auto& o = link_.options_;
  auto& c = link_.counters_;
  std::vector<std::uint8_t> pending(o.agents.size(), 1);
  size_t left = pending.size();
  const auto take = [&] {
    link_.decision_reader_.take_each([&](const tdswitch_msg_SwitchDecision& d, const dds_sample_info_t& info) {
      DropCounters& drops = c.drops;
      const int a = index_of(o.agents, d.agent);
      if (a < 0) {
        ++drops.unknown_agent;
        return;
      }
      if (!link_.gate_.accept(link_.decision_reader_.handle(), info.publication_handle, link_.switch_roles_[a], drops))
        return;
      const Expected e{o.run, episode, 0, pending[a] == 0};
      if (!count(drops, check_decision(e, d.run, d.episode, d.hlp_output, d.hlp_reward))) return;
      next[a] = {d.learning_on, d.hlp_output};
      rewards[a] = d.hlp_reward;
      pending[a] = 0;
      --left;
    });
    return left == 0;
  };
  const auto arrived = [&] { return link_.decision_reader_.has_samples(); };
  // The first decisions wait for the switches' start-up as well.
  const nanoseconds timeout = episode == 1 ? o.episode_timeout * 2 : o.episode_timeout;
  link_.await_all(link_.decisions_, timeout, episode, "switch decision", pending, link_.switch_roles_, take, arrived);
  link_.decided_ = episode;
}

}  // namespace tdswitch::deploy
