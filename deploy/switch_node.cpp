#include "deploy/switch_node.hpp"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <vector>

#include "messages/role.hpp"
#include "runtime/loop_stats.hpp"
#include "runtime/topics.hpp"

namespace tdswitch::deploy {

using namespace tdswitch::runtime;

struct SwitchNode::Endpoints {
  Endpoints(const Participant& participant, const SwitchNodeOptions& o, const std::string& role)
      : publisher(participant, partition_qos(o.run)),
        run_subscriber(participant, partition_qos(o.run)),
        report_topic(make_topic<tdswitch_msg_EpisodeReport>(participant)),
        decision_topic(make_topic<tdswitch_msg_SwitchDecision>(participant)),
        result_topic(make_topic<tdswitch_msg_EpisodeResult>(participant)),
        decision_writer(make_writer(publisher, decision_topic)),
        result_reader(make_reader(run_subscriber, result_topic)),
        waitset(participant),
        stats(participant, o.run, role, o.process, Pacing::kLockstep, {}) {
    for (const auto& agent : o.served) {
      subscribers.push_back(std::make_unique<Subscriber>(participant, agent_partition_qos(o.run, agent)));
      report_readers.push_back(std::make_unique<Reader<tdswitch_msg_EpisodeReport>>(
          make_reader(*subscribers.back(), report_topic)));
      waitset.attach(*report_readers.back(), 1);
    }
    waitset.attach(result_reader, 1);
  }
  Publisher publisher;
  Subscriber run_subscriber;
  Topic<tdswitch_msg_EpisodeReport> report_topic;
  Topic<tdswitch_msg_SwitchDecision> decision_topic;
  Topic<tdswitch_msg_EpisodeResult> result_topic;
  // Per served agent (o.served's order): a subscriber in its partition and the reader of its reports.
  std::vector<std::unique_ptr<Subscriber>> subscribers;
  std::vector<std::unique_ptr<Reader<tdswitch_msg_EpisodeReport>>> report_readers;
  Writer<tdswitch_msg_SwitchDecision> decision_writer;
  Reader<tdswitch_msg_EpisodeResult> result_reader;  // the plant's outcomes, every agent's
  WaitSet waitset;
  LoopStatsPublisher stats;
};

SwitchNode::SwitchNode(SwitchNodeOptions options, learning_switch::SwitchPolicy& policy,
                       const plant::EnvironmentSchedule& schedule)
    : options_(std::move(options)),
      policy_(policy),
      schedule_(schedule),
      reports_(options_.served, options_.agents, /*with_results=*/true),
      signals_(options_.stop) {
  if (options_.resume_after > 0) reports_.resume_after(options_.resume_after);
}

SwitchNode::~SwitchNode() = default;

NodeResult SwitchNode::configure() {
  const std::string role = msg::Role::switch_unit(options_.unit).to_string();
  member_ = std::make_unique<RunMembership>(options_.run, role, options_.domain);
  const std::vector<std::string> peers{"plant"};
  if (!member_->wait_for(signals_, peers, options_.startup_timeout)) return NodeResult::kInterrupted;
  endpoints_ = std::make_unique<Endpoints>(member_->participant, options_, role);
  gate_ = std::make_unique<SenderGate>(member_->barrier);
  signals_.notify(endpoints_->waitset);
  if (!member_->settle_claims(peers)) return NodeResult::kInterrupted;
  return NodeResult::kDone;
}

void SwitchNode::publish(int episode, const learning_switch::Decision& d, double reward) {
  for (const auto& a : options_.served) {
    tdswitch_msg_SwitchDecision s{};
    s.agent = const_cast<char*>(a.c_str());
    s.run = const_cast<char*>(options_.run.c_str());
    s.episode = episode;
    s.learning_on = d.learning_on;
    s.hlp_output = d.output;
    s.hlp_reward = reward;
    endpoints_->decision_writer.write(s);
  }
}

NodeResult SwitchNode::run() {
  Endpoints& e = *endpoints_;
  if (options_.resume_after == 0) publish(1, policy_.first_decision(), 0.0);
  const bool team = options_.unit == "team";
  auto last_seen = std::chrono::steady_clock::now();
  while (reports_.next() <= options_.episodes) {
    const auto w = e.waitset.wait(std::chrono::milliseconds(500));
    if (w.shutdown) {
      std::fprintf(stderr, "%s: stopped by signal after episode %d\n", options_.process.c_str(), reports_.next() - 1);
      return NodeResult::kInterrupted;
    }
    for (size_t from = 0; from < e.report_readers.size(); ++from) {
      auto& reader = *e.report_readers[from];
      reader.take_each([&](const tdswitch_msg_EpisodeReport& r, const dds_sample_info_t& info) {
        DropCounters& drops = reports_.drops();
        if (r.agent == nullptr || options_.served[from] != r.agent) {  // or another agent's key in this partition
          ++drops.unknown_agent;
          return;
        }
        role_ = "controller/";  // no allocation once the capacity is there
        role_ += r.agent;
        if (!gate_->accept(reader.handle(), info.publication_handle, role_, drops)) return;
        if (r.run == nullptr || options_.run != r.run) {
          ++drops.wrong_run;
          return;
        }
        if (reports_.add(r.agent, r.episode, facl::TdSummary{r.td_mean, r.td_std, r.td_count}, r.steps))
          last_seen = std::chrono::steady_clock::now();
      });
    }
    e.result_reader.take_each([&](const tdswitch_msg_EpisodeResult& r, const dds_sample_info_t& info) {
      DropCounters& drops = reports_.drops();
      if (!gate_->accept(e.result_reader.handle(), info.publication_handle, "plant", drops)) return;
      if (r.run == nullptr || options_.run != r.run) {
        ++drops.wrong_run;
        return;
      }
      if (r.agent == nullptr) {
        ++drops.unknown_agent;
        return;
      }
      if (reports_.add_result(r.agent, r.episode, r.success)) last_seen = std::chrono::steady_clock::now();
    });
    e.stats.set_drops(loop_stats_drops(reports_.drops()));
    while (reports_.next() <= options_.episodes) {
      const int episode = reports_.next();
      const auto td = reports_.take_complete();
      if (!td) break;
      const facl::TdSummary in = team ? learning_switch::combine_td(*td, options_.combine) : (*td)[0];
      const auto& success = reports_.success();
      const bool all = std::all_of(success.begin(), success.end(), [](std::uint8_t s) { return s != 0; });
      const auto step = policy_.after_episode({in, all}, schedule_.changes_at(episode + 1));
      publish(episode + 1, step.next, step.reward);
      e.stats.count_iteration();
    }
    if (w.timed_out() && reports_.next() <= options_.episodes) {
      member_->barrier.update();
      if (!member_->barrier.present("plant"))
        throw std::runtime_error("lost participant plant (run " + options_.run + ", episode " +
                                 std::to_string(reports_.next()) + ")");
      if (std::chrono::steady_clock::now() - last_seen > std::chrono::duration<double>(options_.idle_timeout_s))
        throw std::runtime_error("no episode report for " + std::to_string(options_.idle_timeout_s) + " s (run " +
                                 options_.run + ")");
    }
  }
  return NodeResult::kDone;
}

void SwitchNode::shutdown() {
  if (!endpoints_) return;
  // The plant needs the last decision: not acknowledged in time is an error.
  endpoints_->decision_writer.require_acks(std::chrono::seconds(2));
  endpoints_->stats.stop();
}

}  // namespace tdswitch::deploy
