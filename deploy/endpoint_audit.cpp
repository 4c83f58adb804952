#include "deploy/endpoint_audit.hpp"

#include <fnmatch.h>

#include <algorithm>
#include <stdexcept>

namespace tdswitch::deploy {

struct EndpointAudit::Seen {
  dds_instance_handle_t instance = 0;
  bool writer = false;
  dds_instance_handle_t participant = 0;
  dds_guid_t participant_key{};
  std::string topic, type;
  std::vector<std::string> partitions;  // empty: the default partition ""
  bool reliable = false;
  dds_durability_kind_t durability = DDS_DURABILITY_VOLATILE;
  std::vector<dds_data_representation_id_t> representations;  // empty: not announced (XCDR1)
};

namespace {

dds_entity_t builtin_reader(const runtime::Participant& participant, dds_entity_t topic, const char* what) {
  return runtime::check(dds_create_reader(participant.handle(), topic, nullptr, nullptr), "dds_create_reader",
                        std::string("endpoint audit: reading ") + what);
}

std::string representation_name(dds_data_representation_id_t r) {
  return r == DDS_DATA_REPRESENTATION_XCDR1 ? "XCDR1" : r == DDS_DATA_REPRESENTATION_XCDR2 ? "XCDR2" : "XML";
}

std::string list(const std::vector<std::string>& v) {
  if (v.empty()) return "the default partition \"\"";
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "'" : ", '") + x + "'";
  return s;
}

// A peer partition (possibly a wildcard, as the monitor's "tdswitch.<run>.agent.*") against ours.
bool partitions_meet(const std::vector<std::string>& theirs, const std::string& ours) {
  const std::vector<std::string> t = theirs.empty() ? std::vector<std::string>{""} : theirs;
  return std::any_of(t.begin(), t.end(), [&](const std::string& p) {
    return p == ours || fnmatch(p.c_str(), ours.c_str(), 0) == 0;
  });
}

}  // namespace

EndpointAudit::EndpointAudit(const runtime::Participant& participant, runtime::DiscoveryBarrier& barrier, std::string who,
                             std::vector<ExpectedPeer> expected)
    : barrier_(barrier), who_(std::move(who)), expected_(std::move(expected)) {
  publications_ = builtin_reader(participant, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, "DCPSPublication");
  subscriptions_ = builtin_reader(participant, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, "DCPSSubscription");
}

EndpointAudit::~EndpointAudit() {
  // The readers go with the participant when it went first.
  if (publications_ > 0) runtime::report_dds_error(dds_delete(publications_), "dds_delete", "endpoint audit", true);
  if (subscriptions_ > 0) runtime::report_dds_error(dds_delete(subscriptions_), "dds_delete", "endpoint audit", true);
}

void EndpointAudit::update() {
  for (const dds_entity_t reader : {publications_, subscriptions_}) {
    constexpr int kBatch = 32;
    for (;;) {
      void* samples[kBatch] = {nullptr};
      dds_sample_info_t infos[kBatch];
      const dds_return_t n = runtime::check(dds_take(reader, samples, infos, kBatch, kBatch), "dds_take",
                                            "endpoint audit: taking discovered endpoints");
      if (n == 0) break;
      for (int i = 0; i < n; ++i) {
        const auto& info = infos[i];
        const auto gone = std::remove_if(seen_.begin(), seen_.end(),
                                         [&](const Seen& s) { return s.instance == info.instance_handle; });
        seen_.erase(gone, seen_.end());
        if (!info.valid_data || info.instance_state != DDS_IST_ALIVE) continue;
        const auto* e = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
        Seen s;
        s.instance = info.instance_handle;
        s.writer = reader == publications_;
        s.participant = e->participant_instance_handle;
        s.participant_key = e->participant_key;
        s.topic = e->topic_name ? e->topic_name : "";
        s.type = e->type_name ? e->type_name : "";
        uint32_t np = 0;
        char** ps = nullptr;
        if (e->qos && dds_qget_partition(e->qos, &np, &ps)) {
          for (uint32_t k = 0; k < np; ++k) {
            s.partitions.emplace_back(ps[k]);
            dds_free(ps[k]);
          }
          dds_free(ps);
        }
        // A policy the peer did not announce (dds_qget_* false) has the DDS default.
        dds_reliability_kind_t rel = s.writer ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT;
        if (e->qos && !dds_qget_reliability(e->qos, &rel, nullptr))
          rel = s.writer ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT;
        s.reliable = rel == DDS_RELIABILITY_RELIABLE;
        if (e->qos && !dds_qget_durability(e->qos, &s.durability)) s.durability = DDS_DURABILITY_VOLATILE;
        uint32_t nr = 0;
        dds_data_representation_id_t* rs = nullptr;
        if (e->qos && dds_qget_data_representation(e->qos, &nr, &rs)) {
          s.representations.assign(rs, rs + nr);
          dds_free(rs);
        }
        seen_.push_back(std::move(s));
      }
      runtime::check(dds_return_loan(reader, samples, n), "dds_return_loan", "endpoint audit: returning a loan");
      if (n < kBatch) break;
    }
  }
}

std::vector<std::string> EndpointAudit::mismatches() {
  update();
  barrier_.update();
  std::vector<std::string> out;
  for (const Seen& s : seen_) {
    const auto role = barrier_.role_of(s.participant, s.participant_key);
    if (!role) continue;
    for (const ExpectedPeer& x : expected_) {
      if (x.role != *role || x.peer_writes != s.writer || x.topic != s.topic) continue;
      const std::string peer = "the " + std::string(s.writer ? "writer" : "reader") + " of " + *role;
      const std::string mine = "the " + who_ + "'s " + (s.writer ? "reader" : "writer");
      const std::string head = "topic " + x.topic + ": " + peer + " does not match " + mine + ": ";
      if (s.type != x.type) {
        out.push_back(head + "type: it has type '" + s.type + "', " + mine + " '" + x.type + "'");
        continue;
      }
      if (!partitions_meet(s.partitions, x.partition)) {
        // The plant has one endpoint per agent, each in that agent's partition: only when none of
        // the peer's endpoints of this topic meets ours is the partition wrong.
        const bool another_meets = std::any_of(seen_.begin(), seen_.end(), [&](const Seen& o) {
          return &o != &s && o.writer == s.writer && o.topic == s.topic && o.type == s.type &&
                 barrier_.role_of(o.participant, o.participant_key) == role && partitions_meet(o.partitions, x.partition);
        });
        if (!another_meets)
          out.push_back(head + "partition: it is in " + list(s.partitions) + ", " + mine + " in '" + x.partition + "'");
        continue;
      }
      // The writer offers, the reader requests: reliable > best effort, transient-local > volatile.
      const bool w_rel = s.writer ? s.reliable : x.reliable, r_rel = s.writer ? x.reliable : s.reliable;
      if (r_rel && !w_rel) {
        out.push_back(head + "reliability: the writer offers best-effort, the reader requests reliable");
        continue;
      }
      const int w_dur = s.writer ? static_cast<int>(s.durability) : (x.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
      const int r_dur = s.writer ? (x.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE) : static_cast<int>(s.durability);
      if (w_dur < r_dur) {
        const auto name = [](int d) {
          return d == DDS_DURABILITY_VOLATILE ? "volatile" : d == DDS_DURABILITY_TRANSIENT_LOCAL ? "transient-local" : d == DDS_DURABILITY_TRANSIENT ? "transient" : "persistent";
        };
        out.push_back(head + "durability: the writer offers " + name(w_dur) + ", the reader requests " + name(r_dur));
        continue;
      }
      // Every tdswitch type is @final: written as XCDR1 (docs/protocol.md, "Types").
      const auto& r = s.representations;
      const bool ok = r.empty() || (s.writer ? r.front() == DDS_DATA_REPRESENTATION_XCDR1
                                             : std::find(r.begin(), r.end(), DDS_DATA_REPRESENTATION_XCDR1) != r.end());
      if (!ok) {
        std::string names;
        for (const auto v : r) names += (names.empty() ? "" : ", ") + representation_name(v);
        out.push_back(head + "data representation: it " + (s.writer ? "writes " : "accepts only ") + names +
                      (s.writer ? ", the reader accepts XCDR1" : ", the writer writes XCDR1"));
      }
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  const auto now = std::chrono::steady_clock::now();
  std::map<std::string, std::chrono::steady_clock::time_point> still;
  std::vector<std::string> settled;
  for (auto& line : out) {
    const auto it = first_seen_.find(line);
    const auto since = it == first_seen_.end() ? now : it->second;
    if (now - since >= kSettle) settled.push_back(line);
    still.emplace(std::move(line), since);
  }
  first_seen_ = std::move(still);
  return settled;
}

std::vector<std::string> EndpointAudit::missing() {
  update();
  barrier_.update();
  std::vector<std::string> out;
  for (const ExpectedPeer& x : expected_) {
    if (!x.required || !barrier_.present(x.role)) continue;
    const bool any = std::any_of(seen_.begin(), seen_.end(), [&](const Seen& s) {
      const auto role = barrier_.role_of(s.participant, s.participant_key);
      return role && *role == x.role && s.writer == x.peer_writes && s.topic == x.topic;
    });
    if (!any)
      out.push_back("topic " + x.topic + ": " + x.role + " is in the run but has no " + (x.peer_writes ? "writer" : "reader") +
                    " on it");
  }
  return out;
}

}  // namespace tdswitch::deploy
