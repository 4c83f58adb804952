#include "monitor/run_graph.hpp"

#include <algorithm>
#include <cstring>
#include <set>

#include "runtime/discovery.hpp"
#include "runtime/qos.hpp"

namespace tdswitch::monitor {
namespace {

Guid to_guid(const dds_guid_t& g) {
  Guid out;
  std::memcpy(out.data(), g.v, out.size());
  return out;
}

std::string property(const dds_qos_t* qos, const char* name) {
  char* value = nullptr;
  if (qos == nullptr || !dds_qget_prop(qos, name, &value) || value == nullptr) return {};
  std::string out(value);
  dds_free(value);
  return out;
}

EndpointQos endpoint_qos(const dds_qos_t* qos) {
  EndpointQos q;
  if (qos == nullptr) return q;
  dds_reliability_kind_t reliability{};
  dds_duration_t blocking = 0;
  if (dds_qget_reliability(qos, &reliability, &blocking)) q.reliable = reliability == DDS_RELIABILITY_RELIABLE;
  dds_durability_kind_t durability{};
  if (dds_qget_durability(qos, &durability)) q.transient_local = durability >= DDS_DURABILITY_TRANSIENT_LOCAL;
  dds_history_kind_t history{};
  int32_t depth = 1;
  if (dds_qget_history(qos, &history, &depth)) q.depth = history == DDS_HISTORY_KEEP_ALL ? -1 : depth;
  dds_duration_t deadline = DDS_INFINITY;
  if (dds_qget_deadline(qos, &deadline)) q.deadline_ns = deadline == DDS_INFINITY ? -1 : deadline;
  return q;
}

std::vector<std::string> partitions(const dds_qos_t* qos) {
  std::vector<std::string> out;
  uint32_t n = 0;
  char** ps = nullptr;
  if (qos == nullptr || !dds_qget_partition(qos, &n, &ps)) return out;
  for (uint32_t i = 0; i < n; ++i) {
    out.emplace_back(ps[i]);
    dds_free(ps[i]);
  }
  dds_free(ps);
  return out;
}

// The run's partition "tdswitch.<run>" or one of its agents' "tdswitch.<run>.agent.<agent>".
bool in_run(const EndpointInfo& e, const std::string& partition) {
  const std::string agents = partition + ".agent.";
  return std::any_of(e.partitions.begin(), e.partitions.end(), [&](const std::string& p) {
    return p == partition || p.rfind(agents, 0) == 0;
  });
}

bool common_partition(const EndpointInfo& a, const EndpointInfo& b) {
  // No partition QoS is the default partition "".
  const std::vector<std::string> none{""};
  const auto& pa = a.partitions.empty() ? none : a.partitions;
  const auto& pb = b.partitions.empty() ? none : b.partitions;
  return std::any_of(pa.begin(), pa.end(), [&](const std::string& p) {
    return std::find(pb.begin(), pb.end(), p) != pb.end();
  });
}

}  // namespace

std::string EndpointQos::describe() const {
  std::string s = reliable ? "reliable" : "best-effort";
  s += transient_local ? " transient-local" : " volatile";
  s += depth < 0 ? " keep-all" : " keep-last " + std::to_string(depth);
  if (deadline_ns >= 0) {
    const double ms = static_cast<double>(deadline_ns) / 1e6;
    char buf[48];
    std::snprintf(buf, sizeof buf, " deadline %g ms", ms);
    s += buf;
  }
  return s;
}

bool qos_compatible(const EndpointQos& offered, const EndpointQos& requested) {
  if (requested.reliable && !offered.reliable) return false;
  if (requested.transient_local && !offered.transient_local) return false;
  if (requested.deadline_ns >= 0 && (offered.deadline_ns < 0 || offered.deadline_ns > requested.deadline_ns))
    return false;
  return true;
}

RunGraph::RunGraph(const runtime::Participant& participant)
    : secret_(participant.config().discovery),
      participants_reader_(participant.handle(), DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr,
                           "the built-in DCPSParticipant topic"),
      publications_reader_(participant.handle(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr,
                           "the built-in DCPSPublication topic"),
      subscriptions_reader_(participant.handle(), DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr,
                            "the built-in DCPSSubscription topic") {
  dds_guid_t g;
  runtime::check(dds_get_guid(participant.handle(), &g), "dds_get_guid", "reading the monitor's participant GUID");
  self_ = to_guid(g);
}

bool RunGraph::update() {
  bool changed = false;
  // A "not alive" sample of a built-in topic may carry no data: the instance handle, remembered from
  // its earlier samples, says whose it is.
  participants_reader_.take_each(
      [&](const dds_builtintopic_participant_t& s, const dds_sample_info_t& info) {
        const Guid guid = to_guid(s.key);
        if (guid == self_) return;
        changed = true;
        guid_of_handle_[info.instance_handle] = guid;
        ParticipantInfo& p = participants_[guid];
        p.guid = guid;
        p.alive = info.instance_state == DDS_IST_ALIVE;
        // Only an identity this monitor can verify: a plain one without --secure, a sealed one that
        // opens with its deployment's secret under --secure (runtime/sealed_identity.hpp).
        if (auto id = runtime::announced_identity(s, secret_)) {
          p.run = id->run;
          p.role = id->role;
        }
        if (auto v = property(s.qos, "__ProcessName"); !v.empty()) p.process = v;
        if (auto v = property(s.qos, "__Pid"); !v.empty()) p.pid = v;
        if (auto v = property(s.qos, "__Hostname"); !v.empty()) p.host = v;
      },
      [&](const dds_sample_info_t& info) {
        if (info.instance_state == DDS_IST_ALIVE) return;
        const auto h = guid_of_handle_.find(info.instance_handle);
        if (h == guid_of_handle_.end()) return;
        const auto it = participants_.find(h->second);
        if (it != participants_.end()) {
          it->second.alive = false;
          changed = true;
        }
      });
  // Endpoints of participants that left vanish with them.
  auto take_endpoints = [&](runtime::Reader<dds_builtintopic_endpoint_t>& reader, bool writer) {
    reader.take_each(
        [&](const dds_builtintopic_endpoint_t& s, const dds_sample_info_t& info) {
          const Guid guid = to_guid(s.key);
          changed = true;
          guid_of_handle_[info.instance_handle] = guid;
          if (info.instance_state != DDS_IST_ALIVE) {
            endpoints_.erase(guid);
            return;
          }
          EndpointInfo e;
          e.guid = guid;
          e.participant = to_guid(s.participant_key);
          e.writer = writer;
          e.topic = s.topic_name ? s.topic_name : "";
          e.type = s.type_name ? s.type_name : "";
          e.partitions = partitions(s.qos);
          e.qos = endpoint_qos(s.qos);
          endpoints_[guid] = std::move(e);
        },
        [&](const dds_sample_info_t& info) {
          if (info.instance_state == DDS_IST_ALIVE) return;
          const auto h = guid_of_handle_.find(info.instance_handle);
          if (h == guid_of_handle_.end()) return;
          endpoints_.erase(h->second);
          changed = true;
        });
  };
  take_endpoints(publications_reader_, true);
  take_endpoints(subscriptions_reader_, false);
  for (auto it = endpoints_.begin(); it != endpoints_.end();) {
    const auto p = participants_.find(it->second.participant);
    if (it->second.participant == self_ || (p != participants_.end() && !p->second.alive))
      it = endpoints_.erase(it);
    else
      ++it;
  }
  return changed;
}

std::vector<std::string> RunGraph::runs() const {
  std::set<std::string> out;
  for (const auto& [guid, p] : participants_)
    if (p.alive && !p.run.empty()) out.insert(p.run);
  return {out.begin(), out.end()};
}

std::vector<ParticipantInfo> RunGraph::participants(const std::string& run) const {
  std::vector<ParticipantInfo> out;
  for (const auto& [guid, p] : participants_)
    if (p.run == run) out.push_back(p);
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.role < b.role; });
  return out;
}

std::vector<EndpointInfo> RunGraph::endpoints(const std::string& run) const {
  const std::string partition = runtime::partition_name(run);
  std::vector<EndpointInfo> out;
  for (const auto& [guid, e] : endpoints_)
    if (in_run(e, partition)) out.push_back(e);
  std::sort(out.begin(), out.end(), [this](const auto& a, const auto& b) {
    if (a.topic != b.topic) return a.topic < b.topic;
    if (a.writer != b.writer) return a.writer;
    return role_of(a) < role_of(b);
  });
  return out;
}

std::vector<EndpointInfo> RunGraph::matched(const std::string& run, const EndpointInfo& e) const {
  std::vector<EndpointInfo> out;
  for (const auto& other : endpoints(run)) {
    if (other.writer == e.writer || other.topic != e.topic || !common_partition(e, other)) continue;
    const EndpointQos& offered = e.writer ? e.qos : other.qos;
    const EndpointQos& requested = e.writer ? other.qos : e.qos;
    if (qos_compatible(offered, requested)) out.push_back(other);
  }
  return out;
}

const ParticipantInfo* RunGraph::participant(const Guid& guid) const {
  const auto it = participants_.find(guid);
  return it == participants_.end() ? nullptr : &it->second;
}

std::string RunGraph::role_of(const EndpointInfo& e) const {
  const ParticipantInfo* p = participant(e.participant);
  return p && !p->role.empty() ? p->role : "?";
}

bool RunGraph::has_writer(const std::string& run, const std::string& role, const std::string& topic) const {
  for (const auto& e : endpoints(run))
    if (e.writer && e.topic == topic && role_of(e) == role) return true;
  return false;
}

bool RunGraph::seen(const std::string& run, const std::string& role) const {
  return std::any_of(participants_.begin(), participants_.end(),
                     [&](const auto& kv) { return kv.second.run == run && kv.second.role == role; });
}

bool RunGraph::alive(const std::string& run, const std::string& role) const {
  return std::any_of(participants_.begin(), participants_.end(), [&](const auto& kv) {
    return kv.second.alive && kv.second.run == run && kv.second.role == role;
  });
}

std::vector<dds_entity_t> RunGraph::conditions() const {
  return {participants_reader_.read_condition(), publications_reader_.read_condition(),
          subscriptions_reader_.read_condition()};
}

}  // namespace tdswitch::monitor
