#include "deploy/plant_node.hpp"

#include <chrono>
#include <stdexcept>

#include "runtime/loop_stats.hpp"
#include "runtime/topics.hpp"

namespace tdswitch::deploy {

using namespace tdswitch::runtime;

struct PlantNode::Entities {
  Entities(const Participant& participant, DiscoveryBarrier& barrier, const PlantNodeOptions& o)
      : link(participant, barrier, o.link),
        result_publisher(participant, partition_qos(o.link.run)),
        result_topic(make_topic<tdswitch_msg_EpisodeResult>(participant)),
        result_writer(make_writer(result_publisher, result_topic)) {}
  PlantLink link;
  std::unique_ptr<LoopStatsPublisher> stats;
  std::unique_ptr<DdsAgentPort> agents;
  std::unique_ptr<DdsSwitchPort> switches;
  // EpisodeResult: the outcome and success ratio, which only the plant knows, for tdswitch-monitor.
  Publisher result_publisher;
  Topic<tdswitch_msg_EpisodeResult> result_topic;
  Writer<tdswitch_msg_EpisodeResult> result_writer;
};

PlantNode::PlantNode(PlantNodeOptions options) : options_(std::move(options)) {}

PlantNode::~PlantNode() = default;

NodeResult PlantNode::configure() {
  const PlantLinkOptions& o = options_.link;
  const auto startup_timeout =
      std::chrono::nanoseconds(static_cast<std::int64_t>(options_.startup_timeout_s * 1e9));
  member_ = std::make_unique<RunMembership>(o.run, "plant", options_.domain);
  std::vector<std::string> roles;
  for (const auto& a : o.agents) roles.push_back("controller/" + a);
  for (const auto& u : o.units) roles.push_back("switch/" + u);
  if (!member_->wait_for(signals_, roles, startup_timeout)) return NodeResult::kInterrupted;
  entities_ = std::make_unique<Entities>(member_->participant, member_->barrier, options_);
  PlantLink& link = entities_->link;
  signals_.notify(link.commands_waitset());
  signals_.notify(link.reports_waitset());
  signals_.notify(link.decisions_waitset());
  signals_.notify(link.driver_waitset());
  if (!link.wait_matched(startup_timeout))
    throw std::runtime_error("the peers of run " + o.run + " were discovered but their endpoints did not match within " +
                             std::to_string(options_.startup_timeout_s) + " s");
  entities_->stats = std::make_unique<LoopStatsPublisher>(member_->participant, o.run, "plant", options_.process, o.pacing,
                                                          o.period);
  entities_->agents = std::make_unique<DdsAgentPort>(link);
  entities_->switches = std::make_unique<DdsSwitchPort>(link);
  entities_->stats->track(&link.counters(), &link.ticks());
  return NodeResult::kDone;
}

plant::AgentPort& PlantNode::agents() { return *entities_->agents; }
plant::SwitchPort& PlantNode::switches() { return *entities_->switches; }
const PortCounters& PlantNode::counters() const { return entities_->link.counters(); }
const LoopRecorder& PlantNode::ticks() const { return entities_->link.ticks(); }

void PlantNode::drive(const std::function<void()>& body) { entities_->agents->drive(body); }

void PlantNode::publish_results(std::span<const plant::EpisodeRecord> records) {
  entities_->stats->set_drops(loop_stats_drops(entities_->link.counters().drops));
  const auto& names = options_.link.agents;
  for (const auto& r : records) {
    const std::string outcome(plant::outcome_name(r.outcome));
    tdswitch_msg_EpisodeResult m{};
    m.agent = const_cast<char*>(names[static_cast<std::size_t>(r.agent)].c_str());
    m.run = const_cast<char*>(options_.link.run.c_str());
    m.episode = r.episode;
    m.outcome = const_cast<char*>(outcome.c_str());
    m.success = r.success;
    m.success_ratio = r.success_ratio;
    m.episode_return = r.episode_return;
    m.steps = r.steps;
    m.learning_on = r.learning_on;
    m.td_mean = r.td.mean;
    m.td_std = r.td.std;
    // For watchers only: a failed write must not end the run. Written even while no monitor is
    // there: the topic is transient-local, so a monitor that joins later gets the last 64.
    (void)entities_->result_writer.try_write(m);
  }
}

void PlantNode::shutdown() {
  if (entities_ && entities_->stats) entities_->stats->stop();
}

}  // namespace tdswitch::deploy
