#include "deploy/plant_node.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "deploy/endpoint_audit.hpp"

#include "messages/role.hpp"
#include "runtime/loop_stats.hpp"
#include "runtime/topics.hpp"

namespace tdswitch::deploy {

using namespace tdswitch::runtime;

struct PlantNode::Entities {
  Entities(const Participant& participant, DiscoveryBarrier& barrier, const PlantNodeOptions& o)
      : link(participant, barrier, o.link) {}
  PlantLink link;
  std::unique_ptr<LoopStatsPublisher> stats;
  std::unique_ptr<DdsAgentPort> agents;
  std::unique_ptr<DdsSwitchPort> switches;
};

namespace {

// What the plant's endpoints need of each peer's (docs/protocol.md, "Topics and QoS").
std::vector<ExpectedPeer> expected_peers(const PlantLinkOptions& o) {
  std::vector<ExpectedPeer> x;
  const std::string run_partition = partition_name(o.run);
  for (const auto& a : o.agents) {
    const std::string role = msg::Role::controller(a).to_string(), part = agent_partition_name(o.run, a);
    x.push_back({"tdswitch_AgentCommand", "tdswitch::msg::AgentCommand", role, true, part, true, false});
    x.push_back({"tdswitch_EpisodeReport", "tdswitch::msg::EpisodeReport", role, true, part, true, true});
    x.push_back({"tdswitch_AgentObservation", "tdswitch::msg::AgentObservation", role, false, part, true, false});
    x.push_back({"tdswitch_EpisodeStart", "tdswitch::msg::EpisodeStart", role, false, run_partition, true, true});
  }
  for (const auto& u : o.units) {
    const std::string role = msg::Role::switch_unit(u).to_string();
    x.push_back({"tdswitch_SwitchDecision", "tdswitch::msg::SwitchDecision", role, true, run_partition, true, true});
    x.push_back({"tdswitch_EpisodeStart", "tdswitch::msg::EpisodeStart", role, false, run_partition, true, true, false});
  }
  return x;
}

std::string joined_lines(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += "\n  " + l;
  return s;
}

}  // namespace

// Until every endpoint matched; a peer endpoint that cannot match is named at once (topic, peer,
// policy: deploy/endpoint_audit), not after the start-up timeout.
void PlantNode::wait_matched(PlantLink& link, std::chrono::nanoseconds timeout) {
  const PlantLinkOptions& o = options_.link;
  EndpointAudit audit(member_->participant, member_->barrier, "plant", expected_peers(o));
  const auto end = std::chrono::steady_clock::now() + timeout;
  constexpr std::chrono::milliseconds kSlice{100};
  for (;;) {
    const auto left = end - std::chrono::steady_clock::now();
    if (link.wait_matched(std::min<std::chrono::nanoseconds>(std::max<std::chrono::nanoseconds>(left, {}), kSlice))) return;
    if (const auto bad = audit.mismatches(); !bad.empty())
      throw std::runtime_error("run " + o.run + ": endpoints that cannot match:" + joined_lines(bad));
    if (std::chrono::steady_clock::now() >= end)
      throw std::runtime_error("the peers of run " + o.run + " were discovered but their endpoints did not match within " +
                               std::to_string(options_.startup_timeout_s) + " s" + joined_lines(audit.missing()));
  }
}

PlantNode::PlantNode(PlantNodeOptions options) : options_(std::move(options)), signals_(options_.stop) {}

PlantNode::~PlantNode() = default;

NodeResult PlantNode::configure() {
  const PlantLinkOptions& o = options_.link;
  const auto startup_timeout =
      std::chrono::nanoseconds(static_cast<std::int64_t>(options_.startup_timeout_s * 1e9));
  member_ = std::make_unique<RunMembership>(o.run, "plant", options_.domain);
  std::vector<std::string> roles;
  for (const auto& a : o.agents) roles.push_back(msg::Role::controller(a).to_string());
  for (const auto& u : o.units) roles.push_back(msg::Role::switch_unit(u).to_string());
  if (!member_->wait_for(signals_, roles, startup_timeout)) return NodeResult::kInterrupted;
  entities_ = std::make_unique<Entities>(member_->participant, member_->barrier, options_);
  PlantLink& link = entities_->link;
  signals_.notify(link.commands_waitset());
  signals_.notify(link.reports_waitset());
  signals_.notify(link.decisions_waitset());
  signals_.notify(link.driver_waitset());
  wait_matched(link, startup_timeout);
  if (!member_->settle_claims(roles)) return NodeResult::kInterrupted;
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

void PlantNode::after_episode() {
  entities_->stats->set_drops(loop_stats_drops(entities_->link.counters().drops));
}

void PlantNode::shutdown() {
  if (entities_ && entities_->stats) entities_->stats->stop();
}

}  // namespace tdswitch::deploy
