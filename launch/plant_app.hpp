#pragma once
// tdswitch-plant's application: the game, the environment schedule and the episode driver of a
// *-deploy experiment (experiments::run_experiment), playing through its peers' ports (the controllers and
// switches behind deploy::PlantNode; in-process fakes in tests). Writes what `tdswitch run` writes
// (OUT/episodes.csv, OUT/summary.json, OUT/config.yaml), plus the transport's "dds" counters and, in
// real time, "realtime" statistics in summary.json (deploy/plant_summary); after a failure, those
// and the error in OUT/summary.failed.json.
#include <functional>
#include <memory>
#include <string>

#include "assembly/config.hpp"
#include "deploy/dds_ports.hpp"
#include "deploy/node_result.hpp"
#include "deploy/plant_node.hpp"
#include "experiments/experiments.hpp"
#include "launch/node_options.hpp"
#include "plant/ports.hpp"
#include "runtime/timing_series.hpp"

namespace tdswitch::launch {

// The plant's side of the transport as its application uses it (deploy::PlantNode's interface).
class PlantPeers {
 public:
  virtual ~PlantPeers() = default;
  virtual deploy::NodeResult configure() = 0;
  virtual plant::AgentPort& agents() = 0;
  virtual plant::SwitchPort& switches() = 0;
  virtual void after_episode() = 0;
  virtual void drive(const std::function<void()>& body) = 0;
  virtual void shutdown() = 0;
  virtual bool interrupted() const = 0;  // a signal stopped the run
  virtual const deploy::PortCounters& counters() const = 0;
  virtual const runtime::LoopRecorder& ticks() const = 0;
};

class CyclonePlant final : public PlantPeers {
 public:
  explicit CyclonePlant(deploy::PlantNodeOptions options) : node_(std::move(options)) {}
  deploy::NodeResult configure() override { return node_.configure(); }
  plant::AgentPort& agents() override { return node_.agents(); }
  plant::SwitchPort& switches() override { return node_.switches(); }
  void after_episode() override { node_.after_episode(); }
  void drive(const std::function<void()>& body) override { node_.drive(body); }
  void shutdown() override { node_.shutdown(); }
  bool interrupted() const override { return node_.interrupted(); }
  const deploy::PortCounters& counters() const override { return node_.counters(); }
  const runtime::LoopRecorder& ticks() const override { return node_.ticks(); }

 private:
  deploy::PlantNode node_;
};

// What the plant's peers are made from: the run's agents and switch units, the game's sizes.
struct PlantPeersSpec {
  deploy::PlantLinkOptions link;
};
using PlantPeersFactory = std::function<std::unique_ptr<PlantPeers>(const PlantPeersSpec&)>;

struct PlantFlags {
  std::string out;
  double step_timeout_s = 2.0;     // lockstep: for a step's commands
  double episode_timeout_s = 5.0;  // for reports and decisions
  bool quiet = false;
};

class PlantApp final {
 public:
  // `config`: the run's, from NodeOptions::make_config.
  PlantApp(const NodeOptions& node, const PlantFlags& flags, const assembly::Config& config);
  // kExitOk; throws Interrupted when a signal stopped the run, the run's error otherwise.
  int run(const PlantPeersFactory& make_peers);

 private:
  int finish_without_peers(experiments::RunRequest& request, double period_s);
  int play(experiments::RunRequest& request, PlantPeers& peers, double period_s);
  const NodeOptions& node_;
  const PlantFlags& flags_;
  const assembly::Config& config_;
};

}  // namespace tdswitch::launch
