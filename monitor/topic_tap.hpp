#pragma once
// A monitor's reader of one tdswitch topic, its samples as JSON (the IDL field names, in order).
//
// QoS: as the topic's writers offer it (runtime/qos.hpp), so that a late joiner gets the
// transient-local history at once, with three changes that keep the monitor from disturbing a run:
// AgentObservation and AgentCommand are read best-effort (a reliable reader makes the writer keep
// and re-send samples for it); no deadline is requested (any offered deadline matches, and the
// monitor raises no deadline events); and the history is deeper (a slow console must not lose
// samples of one instance between two takes).
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "runtime/dds.hpp"
#include "runtime/qos.hpp"

namespace tdswitch::monitor {

using Json = nlohmann::ordered_json;

struct TapSample {
  Json fields;                  // the sample
  std::int64_t source_ns = 0;   // the writer's timestamp (its clock)
  std::string key;              // the instance: agent, run or participant
  std::int64_t episode = -1;    // -1 when the type has none
  std::int64_t step = -1;
};

// "AgentObservation", "tdswitch_AgentObservation" (any case) -> the topic; nullopt if unknown.
std::optional<runtime::TopicKind> find_topic(std::string_view name);
std::string_view short_name(runtime::TopicKind kind);  // "AgentObservation"
std::string known_topics();  // "EpisodeStart, AgentObservation, ..."
// A default sample of `kind` as JSON: the field names, e.g. for a CSV header.
Json prototype(runtime::TopicKind kind);
runtime::Qos monitor_reader_qos(runtime::TopicKind kind);

class Tap {
 public:
  virtual ~Tap() = default;
  // Takes what the reader holds; returns the number of samples with data.
  virtual std::size_t take(const std::function<void(const TapSample&)>& on_sample) = 0;
  virtual dds_entity_t read_condition() const = 0;
  virtual runtime::TopicKind kind() const = 0;
};

// `subscriber` is in the run's partition; both must outlive the tap.
std::unique_ptr<Tap> make_tap(const runtime::Participant& participant, const runtime::Subscriber& subscriber,
                              runtime::TopicKind kind);

}  // namespace tdswitch::monitor
