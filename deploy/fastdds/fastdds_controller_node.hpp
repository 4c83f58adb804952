#pragma once
// tdswitch-controller-fastdds's node: one agent's LLP behind eProsima Fast DDS 2.9, written against
// docs/protocol.md. The logic is the Cyclone controller's (ControllerProtocol, DDS-free); only the
// transport is new. It speaks the wire contract:
//
//   participant   user data and name tdswitch:<run>:controller/<agent>; UDPv4 on 127.0.0.1 only,
//                 initial peers 127.0.0.1 at the RTPS ports of participant indices 0..32 (Cyclone's
//                 embedded config), lease 2 s, announcements every 250 ms
//   reads         EpisodeStart (tdswitch.<run>), AgentObservation (tdswitch.<run>.agent.<agent>),
//                 only from the writers of the participant that holds the role "plant"
//   writes        AgentCommand, EpisodeReport (tdswitch.<run>.agent.<agent>), LoopStats
//                 (tdswitch.<run>, about 1 Hz, only while a reader is matched)
//
//   configure()  joins the run, waits for the plant, makes the endpoints and waits until the plant
//                subscribes to commands
//   run()        answers every observation inside Fast DDS's data-available listener, until the
//                last episode's EpisodeReport is out
//   shutdown()   lets the last samples be acknowledged
//
// Every QoS policy of every endpoint is set explicitly (the two vendors' defaults differ). The
// types are registered without TypeObject (fastddsgen without -typeobject): Fast DDS 2.9 then
// matches on the type name, not on Cyclone's type hashes.
//
// `wrong` is a test aid (tdswitch-controller-fastdds --wrong-qos POLICY): one setting made wrong on
// purpose, so that the Cyclone side's mismatch report (deploy/endpoint_audit) can be shown to name it.
#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "controllers/llp_agent.hpp"
#include "deploy/controller_protocol.hpp"
#include "deploy/node_result.hpp"
#include "runtime/stop_signal.hpp"

namespace tdswitch::deploy::fastdds {

enum class WrongQos { kNone, kReliability, kDurability, kPartition, kType };
// "reliability", "durability", "partition", "type"; std::invalid_argument otherwise, and for
// "data_representation", which Fast DDS 2.9 cannot put on the wire (it announces none).
WrongQos parse_wrong_qos(const std::string& name);

// runtime::validate_run_id's rule (docs/protocol.md, "Partitions"), without linking Cyclone:
// std::invalid_argument naming `what` unless `value` is 1-64 of A-Z a-z 0-9 . _ -.
void validate_name(const std::string& what, const std::string& value);
// --secure and --dds-config, which only the Cyclone controller honours: std::invalid_argument
// naming the one given.
void refuse_cyclone_only_flags(const std::string& secure, const std::string& dds_config);

struct FastDdsControllerOptions {
  std::string run;
  int domain = 0;
  std::string agent;
  std::string process = "tdswitch-controller-fastdds";
  bool realtime = false;
  std::chrono::nanoseconds period{0};  // the game's dt: the real-time deadline
  std::chrono::nanoseconds startup_timeout = std::chrono::seconds(10);
  double idle_timeout_s = 30.0;
  int episodes = 0;
  int observation_size = 0;
  bool deadline_qos = false;  // real time: the deadline QoS = period on AgentObservation/AgentCommand
  WrongQos wrong = WrongQos::kNone;
  runtime::StopToken stop;  // the process's stop request, which the node's waits poll (every 50 ms at most)
};

class FastDdsControllerNode final {
 public:
  FastDdsControllerNode(FastDdsControllerOptions options, controllers::LlpAgent& agent);
  ~FastDdsControllerNode();
  FastDdsControllerNode(const FastDdsControllerNode&) = delete;
  FastDdsControllerNode& operator=(const FastDdsControllerNode&) = delete;

  NodeResult configure();
  NodeResult run();
  void shutdown();
  const ControllerProtocol& protocol() const { return protocol_; }
  ControllerProtocol& protocol() { return protocol_; }

  // Listener entry points (Fast DDS's threads).
  struct Impl;

 private:
  FastDdsControllerOptions options_;
  ControllerProtocol protocol_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tdswitch::deploy::fastdds
