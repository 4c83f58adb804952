#include "deploy/plant_node.hpp"

#include <chrono>
#include <stdexcept>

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

void PlantNode::after_episode() {
  entities_->stats->set_drops(loop_stats_drops(entities_->link.counters().drops));
}

void PlantNode::shutdown() {
  if (entities_ && entities_->stats) entities_->stats->stop();
}

}  // namespace tdswitch::deploy
