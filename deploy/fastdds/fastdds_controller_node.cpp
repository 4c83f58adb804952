#include "deploy/fastdds/fastdds_controller_node.hpp"

#include <cstdlib>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <thread>
#include <vector>

#include <unistd.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

// fastddsgen's output of idl/tdswitch.idl (deploy/fastdds/CMakeLists.txt); never idlc's tdswitch.h.
#include "fastdds_types/tdswitchPubSubTypes.h"
#include "deploy/fastdds/fastdds_qos.hpp"
#include "messages/role.hpp"
#include "runtime/topic_table.hpp"

namespace tdswitch::deploy::fastdds {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
using eprosima::fastrtps::Duration_t;
using eprosima::fastrtps::types::ReturnCode_t;
namespace wire = ::tdswitch_wire::msg;  // fastddsgen's classes (the IDL's module, renamed for C++)

namespace {

// The RTPS port mapping both vendors use: PB 7400, DG 250, PG 2, d1 10 (SPDP unicast). Cyclone's
// embedded config lets participant indices 0..32 (MaxAutoParticipantIndex).
constexpr int kMaxParticipantIndex = 32;
// What shutdown() waits for the last samples' acknowledgements (as the Cyclone controller).
constexpr int kAckWaitSeconds = 2;

using runtime::TopicKind;

std::string type_name(TopicKind kind) { return std::string(runtime::topic_spec(kind).type_name); }

// Fast DDS's return codes by name (fastrtps/types/TypesBase.h); it has no strretcode of its own.
std::string retcode_name(const ReturnCode_t& rc) {
  static constexpr const char* kNames[] = {"RETCODE_OK", "RETCODE_ERROR", "RETCODE_UNSUPPORTED",
                                           "RETCODE_BAD_PARAMETER", "RETCODE_PRECONDITION_NOT_MET",
                                           "RETCODE_OUT_OF_RESOURCES", "RETCODE_NOT_ENABLED",
                                           "RETCODE_IMMUTABLE_POLICY", "RETCODE_INCONSISTENT_POLICY",
                                           "RETCODE_ALREADY_DELETED", "RETCODE_TIMEOUT", "RETCODE_NO_DATA",
                                           "RETCODE_ILLEGAL_OPERATION", "RETCODE_NOT_ALLOWED_BY_SECURITY"};
  const std::uint32_t value = rc();
  return value < std::size(kNames) ? kNames[value] : "return code " + std::to_string(value);
}

// A Fast DDS call that failed: an error naming the call and its return code.
[[noreturn]] void fail(const std::string& call, const ReturnCode_t& rc) {
  throw std::runtime_error("Fast DDS: " + call + ": " + retcode_name(rc));
}

void check(const ReturnCode_t& rc, const std::string& call) {
  if (rc != ReturnCode_t::RETCODE_OK) fail(call, rc);
}

// take_next_sample: true with a sample, false when the reader is empty (RETCODE_NO_DATA).
bool took(const ReturnCode_t& rc, TopicKind kind) {
  if (rc == ReturnCode_t::RETCODE_NO_DATA) return false;
  check(rc, "DataReader::take_next_sample " + std::string(runtime::topic_name(kind)));
  return true;
}

// Where nothing can be thrown (the destructor, LoopStats for watchers only): said on stderr.
void report(const ReturnCode_t& rc, const std::string& call) {
  if (rc != ReturnCode_t::RETCODE_OK)
    std::fprintf(stderr, "tdswitch-controller-fastdds: Fast DDS: %s: %s\n", call.c_str(), retcode_name(rc).c_str());
}

std::optional<std::pair<std::string, std::string>> parse_identity(const std::string& s) {
  // tdswitch:<run>:<role>; neither run nor role holds ':'.
  constexpr std::string_view kPrefix = "tdswitch:";
  if (s.rfind(kPrefix, 0) != 0) return std::nullopt;
  const auto colon = s.find(':', kPrefix.size());
  if (colon == std::string::npos || colon == kPrefix.size() || colon + 1 == s.size()) return std::nullopt;
  if (s.find(':', colon + 1) != std::string::npos) return std::nullopt;
  return std::make_pair(s.substr(kPrefix.size(), colon - kPrefix.size()), s.substr(colon + 1));
}

std::string prefix_text(const rtps::GuidPrefix_t& p) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%02x%02x%02x%02x.%02x%02x%02x%02x.%02x%02x%02x%02x", p.value[0], p.value[1],
                p.value[2], p.value[3], p.value[4], p.value[5], p.value[6], p.value[7], p.value[8], p.value[9],
                p.value[10], p.value[11]);
  return buf;
}

}  // namespace

WrongQos parse_wrong_qos(const std::string& name) {
  if (name.empty() || name == "none") return WrongQos::kNone;
  if (name == "reliability") return WrongQos::kReliability;
  if (name == "durability") return WrongQos::kDurability;
  if (name == "partition") return WrongQos::kPartition;
  if (name == "type") return WrongQos::kType;
  // Fast DDS 2.9 puts no PID_DATA_REPRESENTATION in its endpoint announcements (seen with tshark),
  // whatever the QoS says, and always writes XCDR1: a wrong one cannot be shown from here
  // (tests/deploy/endpoint_audit_test.cpp shows it with a Cyclone peer).
  if (name == "data_representation")
    throw std::invalid_argument("--wrong-qos data_representation: Fast DDS 2.9 announces no data representation, so "
                                "a wrong one never reaches the wire (see docs/protocol.md, section 8)");
  throw std::invalid_argument("--wrong-qos " + name +
                              ": one of reliability, durability, partition, type");
}

void validate_name(const std::string& what, const std::string& value) {
  bool ok = !value.empty() && value.size() <= 64;
  for (const char c : value)
    ok = ok && ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-');
  if (!ok) throw std::invalid_argument(what + " '" + value + "': must be 1-64 characters of A-Z a-z 0-9 . _ -");
}

void refuse_cyclone_only_flags(const std::string& secure, const std::string& dds_config) {
  if (!secure.empty())
    throw std::invalid_argument("--secure: tdswitch-controller-fastdds has no DDS Security; use tdswitch-controller");
  if (!dds_config.empty())
    throw std::invalid_argument("--dds-config " + dds_config +
                                ": a Cyclone DDS XML file; tdswitch-controller-fastdds configures Fast DDS itself "
                                "(UDPv4 on 127.0.0.1, docs/protocol.md)");
}

struct FastDdsControllerNode::Impl final : dds::DomainParticipantListener {
  Impl(FastDdsControllerNode& node) : node_(node), o_(node.options_) {}
  ~Impl() override { destroy(); }

  FastDdsControllerNode& node_;
  const FastDdsControllerOptions& o_;
  dds::DomainParticipant* participant = nullptr;
  dds::Publisher* publisher = nullptr;
  dds::Publisher* run_publisher = nullptr;
  dds::Subscriber* subscriber = nullptr;
  dds::Subscriber* agent_subscriber = nullptr;
  dds::DataReader* start_reader = nullptr;
  dds::DataReader* observation_reader = nullptr;
  dds::DataWriter* command_writer = nullptr;
  dds::DataWriter* report_writer = nullptr;
  dds::DataWriter* stats_writer = nullptr;

  // Discovery, from Fast DDS's discovery thread: the run's participants by GUID prefix.
  std::mutex discovery_mutex;
  std::map<rtps::GuidPrefix_t, std::string> roles;  // alive participants of this run
  bool plant_lost = false;

  // The node's state, under `mutex` (the listener's thread and run()'s).
  std::mutex mutex;
  std::chrono::steady_clock::time_point last_seen = std::chrono::steady_clock::now();
  std::optional<rtps::GuidPrefix_t> plant;  // bound on the first sample from the role "plant"
  std::optional<std::string> error;
  bool done = false;
  std::uint64_t iterations = 0;

  wire::EpisodeStart start_sample;
  wire::AgentObservation observation_sample;
  wire::AgentCommand command_sample;
  wire::EpisodeReport report_sample;

  void on_participant_discovery(dds::DomainParticipant*, rtps::ParticipantDiscoveryInfo&& info) override {
    const std::string user(info.info.m_userData.begin(), info.info.m_userData.end());
    std::lock_guard lock(discovery_mutex);
    const auto& prefix = info.info.m_guid.guidPrefix;
    if (info.status == rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT ||
        info.status == rtps::ParticipantDiscoveryInfo::CHANGED_QOS_PARTICIPANT) {
      const auto id = parse_identity(user);
      if (id && id->first == o_.run) roles[prefix] = id->second;
    } else if (info.status == rtps::ParticipantDiscoveryInfo::REMOVED_PARTICIPANT ||
               info.status == rtps::ParticipantDiscoveryInfo::DROPPED_PARTICIPANT) {
      const auto it = roles.find(prefix);
      if (it != roles.end()) {
        if (it->second == "plant") plant_lost = true;
        roles.erase(it);
      }
    }
  }

  std::vector<std::string> holders(const std::string& role) {
    std::lock_guard lock(discovery_mutex);
    std::vector<std::string> out;
    for (const auto& [prefix, r] : roles)
      if (r == role) out.push_back(prefix_text(prefix));
    return out;
  }

  std::optional<std::string> role_of(const rtps::GuidPrefix_t& prefix) {
    std::lock_guard lock(discovery_mutex);
    const auto it = roles.find(prefix);
    if (it == roles.end()) return std::nullopt;
    return it->second;
  }

  // deploy/sender_gate's rule: only the participant that holds "plant", the first one seen.
  bool from_plant(const dds::SampleInfo& info, DropCounters& drops) {
    const rtps::GuidPrefix_t& prefix = info.sample_identity.writer_guid().guidPrefix;
    if (plant && *plant == prefix) return true;
    const auto role = role_of(prefix);
    if (role && *role == "plant" && !plant) {
      plant = prefix;
      return true;
    }
    ++drops.foreign_writer;
    drops.add_foreign_role(!role ? "(no role in this run)" : *role == "plant" ? "plant (a second participant)" : *role);
    return false;
  }

  void create_participant() {
    const std::string role = msg::Role::controller(o_.agent).to_string();
    const std::string identity = "tdswitch:" + o_.run + ":" + role;
    dds::DomainParticipantQos pq = dds::PARTICIPANT_QOS_DEFAULT;
    pq.name(identity);
    pq.user_data().data_vec(std::vector<rtps::octet>(identity.begin(), identity.end()));
    // The properties Cyclone announces of every participant, which tdswitch-monitor list shows.
    char host[256] = {0};
    ::gethostname(host, sizeof host - 1);
    pq.properties().properties().emplace_back("__ProcessName", o_.process, true);
    pq.properties().properties().emplace_back("__Pid", std::to_string(::getpid()), true);
    pq.properties().properties().emplace_back("__Hostname", host, true);
    // Loopback only, UDPv4, no shared memory, no multicast (Cyclone's embedded config does the same).
    pq.transport().use_builtin_transports = false;
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->interfaceWhiteList.push_back("127.0.0.1");
    pq.transport().user_transports.push_back(udp);
    auto& builtin = pq.wire_protocol().builtin;
    builtin.discovery_config.discoveryProtocol = eprosima::fastrtps::rtps::DiscoveryProtocol_t::SIMPLE;
    builtin.discovery_config.leaseDuration = Duration_t(2, 0);  // as Cyclone's embedded config
    builtin.discovery_config.leaseDuration_announcementperiod = Duration_t(0, 250000000);
    builtin.metatrafficMulticastLocatorList.clear();
    builtin.metatrafficUnicastLocatorList.clear();
    rtps::Locator_t any_port;  // null address and port: Fast DDS fills in the well-known unicast port
    builtin.metatrafficUnicastLocatorList.push_back(any_port);
    builtin.initialPeersList.clear();
    for (int i = 0; i <= kMaxParticipantIndex; ++i) {
      rtps::Locator_t peer;
      rtps::IPLocator::setIPv4(peer, 127, 0, 0, 1);
      peer.port = static_cast<uint32_t>(7400 + 250 * o_.domain + 10 + 2 * i);
      builtin.initialPeersList.push_back(peer);
    }
    // Only the participant's discovery (not subject to the mask). No status: a participant (or
    // subscriber) listener with data_on_readers would take the event from the readers' own
    // on_data_available, and the samples would wait for run()'s 20 ms poll.
    participant = dds::DomainParticipantFactory::get_instance()->create_participant(o_.domain, pq, this,
                                                                                     dds::StatusMask::none());
    if (participant == nullptr)
      throw std::runtime_error("Fast DDS: DomainParticipantFactory::create_participant failed for " + identity);
  }

  // The types under their IDL names (or, for --wrong-qos type, AgentCommand under another name).
  std::string command_type() const {
    return type_name(TopicKind::kAgentCommand) + (o_.wrong == WrongQos::kType ? "V2" : "");
  }

  void register_types() {
    const auto reg = [&](dds::TypeSupport type, const std::string& name) {
      check(type.register_type(participant, name), "TypeSupport::register_type " + name);
    };
    reg(dds::TypeSupport(new wire::EpisodeStartPubSubType()), type_name(TopicKind::kEpisodeStart));
    reg(dds::TypeSupport(new wire::AgentObservationPubSubType()), type_name(TopicKind::kAgentObservation));
    reg(dds::TypeSupport(new wire::AgentCommandPubSubType()), command_type());
    reg(dds::TypeSupport(new wire::EpisodeReportPubSubType()), type_name(TopicKind::kEpisodeReport));
    reg(dds::TypeSupport(new wire::LoopStatsPubSubType()), type_name(TopicKind::kLoopStats));
  }

  // Fast DDS's create_* return nullptr on failure.
  template <class T>
  static T* created(T* entity, const std::string& call) {
    if (entity == nullptr) throw std::runtime_error("Fast DDS: " + call + " failed");
    return entity;
  }

  dds::Topic* topic(TopicKind kind, const std::string& type) {
    const std::string name(runtime::topic_name(kind));
    return created(participant->create_topic(name, type, dds::TOPIC_QOS_DEFAULT),
                   "DomainParticipant::create_topic " + name);
  }

  void create_publishers_and_subscribers() {
    const std::string run_partition = runtime::partition_name(o_.run);
    const std::string agent_partition = runtime::agent_partition_name(o_.run, o_.agent);
    const auto in = [](const std::string& partition) { return " (partition " + partition + ")"; };
    dds::PublisherQos pub = dds::PUBLISHER_QOS_DEFAULT;
    const std::string own = o_.wrong == WrongQos::kPartition ? run_partition + ".agents." + o_.agent : agent_partition;
    pub.partition().push_back(own.c_str());
    publisher = created(participant->create_publisher(pub), "DomainParticipant::create_publisher" + in(own));
    dds::PublisherQos run_pub = dds::PUBLISHER_QOS_DEFAULT;
    run_pub.partition().push_back(run_partition.c_str());
    run_publisher =
        created(participant->create_publisher(run_pub), "DomainParticipant::create_publisher" + in(run_partition));
    dds::SubscriberQos sub = dds::SUBSCRIBER_QOS_DEFAULT;
    sub.partition().push_back(run_partition.c_str());
    subscriber = created(participant->create_subscriber(sub), "DomainParticipant::create_subscriber" + in(run_partition));
    dds::SubscriberQos agent_sub = dds::SUBSCRIBER_QOS_DEFAULT;
    agent_sub.partition().push_back(agent_partition.c_str());
    agent_subscriber =
        created(participant->create_subscriber(agent_sub), "DomainParticipant::create_subscriber" + in(agent_partition));
  }

  void create_endpoints() {
    register_types();
    create_publishers_and_subscribers();
    ControllerProfiles q = controller_profiles(o_.realtime, o_.deadline_qos, o_.period);
    if (o_.wrong == WrongQos::kReliability) q.command_writer.reliable = false;
    if (o_.wrong == WrongQos::kDurability) q.report_writer.transient_local = false;
    const auto reader = [](TopicKind kind) { return "Subscriber::create_datareader " + std::string(runtime::topic_name(kind)); };
    const auto writer = [](TopicKind kind) { return "Publisher::create_datawriter " + std::string(runtime::topic_name(kind)); };
    // The listeners are set in run(), once the node is ready.
    start_reader = created(subscriber->create_datareader(topic(TopicKind::kEpisodeStart, type_name(TopicKind::kEpisodeStart)),
                                                         reader_qos(q.start_reader), nullptr, dds::StatusMask::none()),
                           reader(TopicKind::kEpisodeStart));
    observation_reader = created(
        agent_subscriber->create_datareader(topic(TopicKind::kAgentObservation, type_name(TopicKind::kAgentObservation)),
                                            reader_qos(q.observation_reader), nullptr, dds::StatusMask::none()),
        reader(TopicKind::kAgentObservation));
    command_writer = created(
        publisher->create_datawriter(topic(TopicKind::kAgentCommand, command_type()), writer_qos(q.command_writer)),
        writer(TopicKind::kAgentCommand));
    report_writer = created(publisher->create_datawriter(topic(TopicKind::kEpisodeReport, type_name(TopicKind::kEpisodeReport)),
                                                         writer_qos(q.report_writer)),
                            writer(TopicKind::kEpisodeReport));
    stats_writer = created(run_publisher->create_datawriter(topic(TopicKind::kLoopStats, type_name(TopicKind::kLoopStats)),
                                                            writer_qos(q.stats_writer)),
                           writer(TopicKind::kLoopStats));
  }

  struct ReaderListener final : dds::DataReaderListener {
    Impl* impl = nullptr;
    void on_data_available(dds::DataReader* reader) override { impl->process(reader); }
  } reader_listener;

  const bool debug = std::getenv("TDSWITCH_FASTDDS_DEBUG") != nullptr;  // every sample taken, on stderr
  bool ready = false;  // set once run() starts: samples wait in the readers until then

  // Takes from `only` (the reader whose listener fired), or from both (nullptr: before the
  // listeners are set). A listener never takes from the other reader: Fast DDS holds the firing
  // reader's lock during the call, and the other reader's listener may hold that one's, waiting
  // for `mutex`. An observation that comes before its EpisodeStart is kept by the protocol and
  // answered when the start is taken (replay_deferred).
  void process(dds::DataReader* only) {
    std::lock_guard lock(mutex);
    if (!ready || done || error) return;
    try {
      take(only == nullptr || only == start_reader, only == nullptr || only == observation_reader);
    } catch (const std::exception& e) {
      error = e.what();
    }
  }

  void take(bool starts, bool observations) {
    ControllerProtocol& protocol = node_.protocol_;
    DropCounters& drops = protocol.drops();
    dds::SampleInfo info;
    while (starts && took(start_reader->take_next_sample(&start_sample, &info), TopicKind::kEpisodeStart)) {
      if (!info.valid_data || !from_plant(info, drops)) continue;
      if (start_sample.run() != o_.run) {
        ++drops.wrong_run;
        continue;
      }
      bool learning = false;
      for (const auto& l : start_sample.learning())
        if (l.agent() == o_.agent) learning = l.learning_on();
      const bool started = protocol.start(start_sample.episode(), learning);
      if (started) last_seen = std::chrono::steady_clock::now();
      if (debug) std::fprintf(stderr, "EpisodeStart %d learning %d: %s\n", start_sample.episode(), learning, started ? "started" : "refused");
    }
    if (const auto reply = protocol.replay_deferred()) act(*reply);
    while (observations &&
           took(observation_reader->take_next_sample(&observation_sample, &info), TopicKind::kAgentObservation)) {
      if (!info.valid_data || !from_plant(info, drops)) continue;
      const auto& o = observation_sample;
      if (o.agent() != o_.agent) {
        ++drops.unknown_agent;
        continue;
      }
      if (o.run() != o_.run) {
        ++drops.wrong_run;
        continue;
      }
      last_seen = std::chrono::steady_clock::now();
      if (debug)
        std::fprintf(stderr, "%.6f observation %d/%d status %d\n",
                     std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(),
                     o.episode(), o.step(), static_cast<int>(o.status()));
      act(protocol.observe({o.episode(), o.step(), static_cast<msg::StepStatus>(o.status()),
                            std::span<const double>(o.observation().data(), o.observation().size()), o.reward()}));
      if (const auto reply = protocol.replay_deferred()) act(*reply);
    }
    if (const auto reply = protocol.replay_deferred()) act(*reply);
    if (protocol.reported() >= o_.episodes) done = true;
  }

  void act(Reply reply) {
    if (reply == Reply::kDrop || reply == Reply::kDeferred) return;
    const ControllerProtocol& protocol = node_.protocol_;
    const Command& c = protocol.command();
    command_sample.agent(o_.agent);
    command_sample.run(o_.run);
    command_sample.episode(c.episode);
    command_sample.step(c.step);
    command_sample.action(c.action);
    command_sample.td(c.td);
    if (!command_writer->write(&command_sample)) throw std::runtime_error("Fast DDS: DataWriter::write tdswitch_AgentCommand failed");
    if (reply == Reply::kResend) return;
    ++iterations;
    if (reply != Reply::kCommandAndReport) return;
    const Report& r = protocol.report();
    report_sample.agent(o_.agent);
    report_sample.run(o_.run);
    report_sample.episode(r.episode);
    report_sample.td_mean(r.td.mean);
    report_sample.td_std(r.td.std);
    report_sample.td_count(static_cast<int64_t>(r.td.count));
    report_sample.episode_return(0.0);
    report_sample.steps(r.steps);
    report_sample.outcome("");
    report_sample.success(false);
    report_sample.learning_on(r.learning_on);
    if (!report_writer->write(&report_sample)) throw std::runtime_error("Fast DDS: DataWriter::write tdswitch_EpisodeReport failed");
  }

  void publish_stats() {
    dds::PublicationMatchedStatus st;
    const ReturnCode_t matched = stats_writer->get_publication_matched_status(st);
    if (matched != ReturnCode_t::RETCODE_OK) {
      if (!stats_failed) report(matched, "DataWriter::get_publication_matched_status tdswitch_LoopStats");
      stats_failed = true;
      return;
    }
    if (st.current_count <= 0) return;  // written only while watched, as LoopStatsPublisher does
    wire::LoopStats s;
    {
      std::lock_guard lock(mutex);
      const DropCounters& d = node_.protocol_.drops();
      s.dropped().invalid(d.invalid);
      s.dropped().wrong_run(d.wrong_run);
      s.dropped().stale(d.stale);
      s.dropped().future(d.future);
      s.dropped().duplicate(d.duplicate);
      s.dropped().unknown_agent(d.unknown_agent);
      s.dropped().foreign_writer(d.foreign_writer);
      s.iterations(iterations);
    }
    s.participant(msg::Role::controller(o_.agent).to_string());
    s.run(o_.run);
    s.process(o_.process);
    s.pid(static_cast<int32_t>(::getpid()));
    s.nominal_period_ns(o_.realtime ? o_.period.count() : 0);
    if (!stats_writer->write(&s) && !stats_failed) {
      std::fprintf(stderr, "tdswitch-controller-fastdds: Fast DDS: DataWriter::write tdswitch_LoopStats failed\n");
      stats_failed = true;  // said once: LoopStats is for watchers, the run goes on
    }
  }
  bool stats_failed = false;

  void destroy() {
    if (participant == nullptr) return;
    report(participant->set_listener(nullptr), "DomainParticipant::set_listener(nullptr)");
    report(participant->delete_contained_entities(), "DomainParticipant::delete_contained_entities");
    report(dds::DomainParticipantFactory::get_instance()->delete_participant(participant),
           "DomainParticipantFactory::delete_participant");
    participant = nullptr;
  }
};

FastDdsControllerNode::FastDdsControllerNode(FastDdsControllerOptions options, controllers::LlpAgent& agent)
    : options_(std::move(options)), protocol_(agent, options_.observation_size, options_.realtime) {}

FastDdsControllerNode::~FastDdsControllerNode() = default;

NodeResult FastDdsControllerNode::configure() {
  impl_ = std::make_unique<Impl>(*this);
  impl_->reader_listener.impl = impl_.get();
  impl_->create_participant();
  // The discovery barrier: the plant, and nobody else claiming this controller's role or the plant's.
  const auto deadline = std::chrono::steady_clock::now() + options_.startup_timeout;
  const std::string own = msg::Role::controller(options_.agent).to_string();
  while (impl_->holders("plant").empty()) {
    if (options_.stop.stop_requested()) return NodeResult::kInterrupted;
    if (std::chrono::steady_clock::now() > deadline)
      throw std::runtime_error("discovery: run '" + options_.run + "': no participant for plant after " +
                               std::to_string(std::chrono::duration<double>(options_.startup_timeout).count()).substr(0, 4) +
                               " s");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  // As RunMembership::kClaimSettle: a claimant that was there first has announced itself by then.
  std::this_thread::sleep_for(std::chrono::seconds(1));
  std::string twice;
  if (impl_->holders("plant").size() > 1) twice = "plant";
  if (impl_->holders(own).size() > 0) twice += (twice.empty() ? "" : ", ") + own;
  if (!twice.empty())
    throw std::runtime_error("more than one participant claims " + twice + " in run " + options_.run +
                             ": refusing to bind its samples to either");
  impl_->create_endpoints();
  while (true) {
    dds::PublicationMatchedStatus st;
    check(impl_->command_writer->get_publication_matched_status(st),
          "DataWriter::get_publication_matched_status tdswitch_AgentCommand");
    if (st.current_count >= 1) break;
    if (options_.stop.stop_requested()) return NodeResult::kInterrupted;
    if (std::chrono::steady_clock::now() > deadline)
      throw std::runtime_error("the plant of run " + options_.run + " did not subscribe to commands");
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return NodeResult::kDone;
}

NodeResult FastDdsControllerNode::run() {
  Impl& e = *impl_;
  {
    std::lock_guard lock(e.mutex);
    e.ready = true;
    e.last_seen = std::chrono::steady_clock::now();
  }
  e.process(nullptr);  // what arrived before
  // From here on only the listener takes. Fast DDS 2.9 calls on_data_available holding the reader's
  // lock, so a take from this thread (under the node's mutex) while the listener waits for that
  // mutex deadlocks: seen here as a stall after a few hundred steps. A sample that arrives between
  // the take above and the listener being set waits for the next one (the plant re-sends after
  // 100 ms in lockstep; in real time the next tick brings one).
  check(e.start_reader->set_listener(&e.reader_listener, dds::StatusMask::data_available()),
        "DataReader::set_listener tdswitch_EpisodeStart");
  check(e.observation_reader->set_listener(&e.reader_listener, dds::StatusMask::data_available()),
        "DataReader::set_listener tdswitch_AgentObservation");
  auto next_stats = std::chrono::steady_clock::now();
  while (true) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const auto now = std::chrono::steady_clock::now();
    if (now >= next_stats) {
      e.publish_stats();
      next_stats = now + std::chrono::seconds(1);
    }
    std::unique_lock lock(e.mutex);
    if (e.error) throw std::runtime_error(*e.error);
    if (e.done) return NodeResult::kDone;
    if (options_.stop.stop_requested()) {
      std::fprintf(stderr, "%s: stopped by signal after episode %d\n", options_.process.c_str(), protocol_.reported());
      return NodeResult::kInterrupted;
    }
    const auto seen = e.last_seen;
    const int at = protocol_.started();
    lock.unlock();
    bool lost = false;
    {
      std::lock_guard d(e.discovery_mutex);
      lost = e.plant_lost;
    }
    if (lost) throw std::runtime_error("lost participant plant (run " + options_.run + ", episode " + std::to_string(at) + ")");
    if (now - seen > std::chrono::duration<double>(options_.idle_timeout_s))
      throw std::runtime_error("no observation for " + std::to_string(options_.idle_timeout_s) + " s (run " + options_.run + ")");
  }
}

void FastDdsControllerNode::shutdown() {
  if (!impl_ || impl_->participant == nullptr) return;
  {
    std::lock_guard lock(impl_->mutex);
    impl_->ready = false;
  }
  // The last samples acknowledged by every matched reader. Fast DDS 2.9 says a timeout as
  // RETCODE_ERROR, and meets one whenever the plant leaves before acknowledging the last report:
  // it keeps that Cyclone reader matched until the lease ends (seen in deploy.mixed_vendor_*; the
  // plant had the report, the run was complete). So a timeout is said on stderr, not fatal; any
  // other code is an error.
  for (dds::DataWriter* writer : {impl_->command_writer, impl_->report_writer}) {
    const ReturnCode_t rc = writer->wait_for_acknowledgments(Duration_t(kAckWaitSeconds, 0));
    const std::string call = "DataWriter::wait_for_acknowledgments " + writer->get_topic()->get_name();
    if (rc == ReturnCode_t::RETCODE_ERROR || rc == ReturnCode_t::RETCODE_TIMEOUT)
      std::fprintf(stderr, "%s: warning: Fast DDS: %s: %s: not every matched reader acknowledged within %d s\n",
                   options_.process.c_str(), call.c_str(), retcode_name(rc).c_str(), kAckWaitSeconds);
    else
      check(rc, call);
  }
}

}  // namespace tdswitch::deploy::fastdds
