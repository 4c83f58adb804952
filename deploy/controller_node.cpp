#include "deploy/controller_node.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "deploy/endpoint_audit.hpp"
#include "messages/role.hpp"
#include "runtime/loop_stats.hpp"
#include "runtime/topics.hpp"

namespace tdswitch::deploy {

using namespace tdswitch::runtime;

namespace {

// Deeper than the topic's keep-last 1 (kControllerReaderDepth, deploy/controller_protocol.hpp).
Qos deep(TopicKind kind, Pacing pacing, std::chrono::nanoseconds period) {
  QosProfile p = topic_profile(kind, pacing, period);
  p.depth = std::max(p.depth, kControllerReaderDepth);
  return make_qos(p);
}

Pacing step_qos(const ControllerNodeOptions& o) { return step_qos_pacing(o.pacing, o.deadline_qos); }

}  // namespace

struct ControllerNode::Endpoints {
  Endpoints(const Participant& participant, const ControllerNodeOptions& o)
      // Observations, commands and reports in this agent's partition (runtime::agent_partition_qos).
      : publisher(participant, agent_partition_qos(o.run, o.agent)),
        subscriber(participant, partition_qos(o.run)),
        agent_subscriber(participant, agent_partition_qos(o.run, o.agent)),
        start_topic(make_topic<tdswitch_msg_EpisodeStart>(participant)),
        observation_topic(make_topic<tdswitch_msg_AgentObservation>(participant, step_qos(o), o.period)),
        command_topic(make_topic<tdswitch_msg_AgentCommand>(participant, step_qos(o), o.period)),
        report_topic(make_topic<tdswitch_msg_EpisodeReport>(participant)),
        start_reader(subscriber, start_topic, deep(TopicKind::kEpisodeStart, Pacing::kLockstep, {})),
        observation_reader(agent_subscriber, observation_topic, deep(TopicKind::kAgentObservation, step_qos(o), o.period)),
        command_writer(make_writer(publisher, command_topic, step_qos(o), o.period)),
        report_writer(make_writer(publisher, report_topic)),
        waitset(participant),
        done(participant) {
    waitset.attach(done, 3);
  }
  Publisher publisher;
  Subscriber subscriber;
  Subscriber agent_subscriber;  // observations, in this agent's partition: only its own
  Topic<tdswitch_msg_EpisodeStart> start_topic;
  Topic<tdswitch_msg_AgentObservation> observation_topic;
  Topic<tdswitch_msg_AgentCommand> command_topic;
  Topic<tdswitch_msg_EpisodeReport> report_topic;
  Reader<tdswitch_msg_EpisodeStart> start_reader;
  Reader<tdswitch_msg_AgentObservation> observation_reader;
  Writer<tdswitch_msg_AgentCommand> command_writer;
  Writer<tdswitch_msg_EpisodeReport> report_writer;
  WaitSet waitset;
  GuardCondition done;  // set by the listener after the last report
  std::unique_ptr<LoopStatsPublisher> stats;
};

ControllerNode::ControllerNode(ControllerNodeOptions options, controllers::LlpAgent& agent)
    : options_(std::move(options)),
      protocol_(agent, options_.observation_size, options_.pacing == Pacing::kRealtime),
      signals_(options_.stop) {}

ControllerNode::~ControllerNode() = default;

NodeResult ControllerNode::configure() {
  const std::string role = msg::Role::controller(options_.agent).to_string();
  member_ = std::make_unique<RunMembership>(options_.run, role, options_.domain);
  const std::vector<std::string> peers{"plant"};
  if (!member_->wait_for(signals_, peers, options_.startup_timeout)) return NodeResult::kInterrupted;
  endpoints_ = std::make_unique<Endpoints>(member_->participant, options_);
  gate_ = std::make_unique<SenderGate>(member_->barrier);
  signals_.notify(endpoints_->waitset);
  // Until the plant reads the commands; a plant endpoint that cannot match one of ours is named at
  // once (deploy/endpoint_audit: topic, peer, policy), not after the start-up timeout.
  const std::string run_partition = partition_name(options_.run), part = agent_partition_name(options_.run, options_.agent);
  EndpointAudit audit(member_->participant, member_->barrier, role,
                      {{"tdswitch_EpisodeStart", "tdswitch::msg::EpisodeStart", "plant", true, run_partition, true, true},
                       {"tdswitch_AgentObservation", "tdswitch::msg::AgentObservation", "plant", true, part, true, false},
                       {"tdswitch_AgentCommand", "tdswitch::msg::AgentCommand", "plant", false, part, true, false},
                       {"tdswitch_EpisodeReport", "tdswitch::msg::EpisodeReport", "plant", false, part, true, true}});
  const auto end = std::chrono::steady_clock::now() + options_.startup_timeout;
  while (!endpoints_->command_writer.wait_for_readers(
      1, std::clamp<std::chrono::nanoseconds>(end - std::chrono::steady_clock::now(), {}, std::chrono::milliseconds(100)))) {
    if (const auto bad = audit.mismatches(); !bad.empty()) {
      std::string lines;
      for (const auto& l : bad) lines += "\n  " + l;
      throw std::runtime_error("run " + options_.run + ": endpoints that cannot match:" + lines);
    }
    if (std::chrono::steady_clock::now() >= end)
      throw std::runtime_error("the plant of run " + options_.run + " did not subscribe to commands");
  }
  if (!member_->settle_claims(peers)) return NodeResult::kInterrupted;
  endpoints_->stats = std::make_unique<LoopStatsPublisher>(member_->participant, options_.run, role, options_.process,
                                                           options_.pacing, options_.period);
  return NodeResult::kDone;
}

void ControllerNode::act(Reply reply) {
  if (reply == Reply::kDrop || reply == Reply::kDeferred) return;
  const Command& c = protocol_.command();
  tdswitch_msg_AgentCommand command{};
  command.agent = const_cast<char*>(options_.agent.c_str());
  command.run = const_cast<char*>(options_.run.c_str());
  command.episode = c.episode;
  command.step = c.step;
  command.action = c.action;
  command.td = c.td;
  endpoints_->command_writer.write(command);
  if (reply == Reply::kResend) return;  // the plant re-sent: our answer was late or lost
  endpoints_->stats->count_iteration();
  if (reply != Reply::kCommandAndReport) return;
  const Report& r = protocol_.report();
  tdswitch_msg_EpisodeReport report{};
  report.agent = command.agent;
  report.run = command.run;
  report.episode = r.episode;
  report.td_mean = r.td.mean;
  report.td_std = r.td.std;
  report.td_count = r.td.count;
  report.steps = r.steps;
  report.outcome = const_cast<char*>("");
  report.learning_on = r.learning_on;
  endpoints_->report_writer.write(report);
}

void ControllerNode::process() {
  std::lock_guard lock(mutex_);
  Endpoints& e = *endpoints_;
  DropCounters& drops = protocol_.drops();
  e.start_reader.take_each([&](const tdswitch_msg_EpisodeStart& s, const dds_sample_info_t& info) {
    if (!gate_->accept(e.start_reader.handle(), info.publication_handle, "plant", drops)) return;
    if (s.run == nullptr || options_.run != s.run) {
      ++drops.wrong_run;
      return;
    }
    bool learning = false;
    for (std::uint32_t i = 0; i < s.learning._length; ++i)
      if (options_.agent == s.learning._buffer[i].agent) learning = s.learning._buffer[i].learning_on;
    if (protocol_.start(s.episode, learning)) last_seen_ = std::chrono::steady_clock::now();
  });
  if (const auto reply = protocol_.replay_deferred()) act(*reply);
  e.observation_reader.take_each([&](const tdswitch_msg_AgentObservation& o, const dds_sample_info_t& info) {
    if (!gate_->accept(e.observation_reader.handle(), info.publication_handle, "plant", drops)) return;
    if (o.agent == nullptr || options_.agent != o.agent) {  // our partition holds only our agent's
      ++drops.unknown_agent;
      return;
    }
    if (o.run == nullptr || options_.run != o.run) {
      ++drops.wrong_run;
      return;
    }
    last_seen_ = std::chrono::steady_clock::now();
    act(protocol_.observe({o.episode, o.step, static_cast<msg::StepStatus>(o.status),
                           std::span<const double>(o.observation._buffer, o.observation._length), o.reward}));
  });
  if (const auto reply = protocol_.replay_deferred()) act(*reply);
  if (protocol_.reported() >= options_.episodes) e.done.set(true);
}

NodeResult ControllerNode::run() {
  Endpoints& e = *endpoints_;
  // The answer is computed inside the listener (Cyclone's receive thread); this thread supervises.
  listener_ = std::make_unique<Listener>([this] { process(); });
  listener_->attach(e.start_reader);
  listener_->attach(e.observation_reader);
  process();  // what arrived before the listener was set
  constexpr std::chrono::milliseconds kSupervise{500};
  // A wake-up this much past its timeout means the process itself was stopped (SIGSTOP, a stalled
  // VM): the peers may have given it up. It must then name its own stall, not blame the plant.
  constexpr std::chrono::seconds kStall{1};
  std::chrono::steady_clock::time_point stalled_at{};
  double stalled_s = 0.0;
  while (true) {
    const auto due = std::chrono::steady_clock::now() + kSupervise;
    const auto w = e.waitset.wait(kSupervise);
    if (const auto late = std::chrono::steady_clock::now() - due; late > kStall) {
      stalled_at = std::chrono::steady_clock::now();
      stalled_s = std::chrono::duration<double>(late).count();
    }
    std::unique_lock lock(mutex_);
    e.stats->set_drops(loop_stats_drops(protocol_.drops()));  // the listener counts under this lock
    if (const auto error = listener_->error()) {
      lock.unlock();
      listener_->detach_all();
      throw std::runtime_error(*error);
    }
    if (protocol_.reported() >= options_.episodes) return NodeResult::kDone;
    if (w.shutdown) {
      const int reported = protocol_.reported();
      lock.unlock();
      listener_->detach_all();
      // A signal that waited out a stop (the launcher ends a run whose plant gave this node up).
      const std::string stall = stalled_s > 0.0 && std::chrono::steady_clock::now() - stalled_at < std::chrono::seconds(10)
                                    ? " (this controller had been stalled for " + std::to_string(stalled_s).substr(0, 4) + " s)"
                                    : "";
      std::fprintf(stderr, "%s: stopped by signal after episode %d%s\n", options_.process.c_str(), reported, stall.c_str());
      return NodeResult::kInterrupted;
    }
    if (w.timed_out()) {
      const auto seen = last_seen_;
      const int at = protocol_.started();
      member_->barrier.update();  // under the lock: the listener's SenderGate updates it too
      const bool plant_present = member_->barrier.present("plant");
      lock.unlock();
      if (!plant_present) {
        if (stalled_s > 0.0 && std::chrono::steady_clock::now() - stalled_at < std::chrono::seconds(10))
          throw std::runtime_error("this controller was stalled for " + std::to_string(stalled_s).substr(0, 4) +
                                   " s, longer than its lease: the plant ended the run without it (run " + options_.run +
                                   ", episode " + std::to_string(at) + ")");
        throw std::runtime_error("lost participant plant (run " + options_.run + ", episode " + std::to_string(at) + ")");
      }
      if (std::chrono::steady_clock::now() - seen > std::chrono::duration<double>(options_.idle_timeout_s))
        throw std::runtime_error("no observation for " + std::to_string(options_.idle_timeout_s) + " s (run " +
                                 options_.run + ")");
    }
  }
}

void ControllerNode::shutdown() {
  if (listener_) listener_->detach_all();
  if (!endpoints_) return;
  // The plant needs the last command and report: not acknowledged in time is an error.
  endpoints_->command_writer.require_acks(std::chrono::seconds(2));
  endpoints_->report_writer.require_acks(std::chrono::seconds(2));
  if (endpoints_->stats) endpoints_->stats->stop();
}

}  // namespace tdswitch::deploy
