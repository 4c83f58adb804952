#include "monitor/topic_tap.hpp"

#include <algorithm>
#include <cctype>

#include "runtime/topics.hpp"

namespace tdswitch::monitor {
namespace {

using runtime::TopicKind;

std::string str(const char* s) { return s ? s : ""; }

const char* status_name(tdswitch_msg_StepStatus s) {
  switch (s) {
    case tdswitch_msg_STEP_FIRST: return "first";
    case tdswitch_msg_STEP_RUNNING: return "running";
    case tdswitch_msg_STEP_TERMINAL: return "terminal";
    case tdswitch_msg_STEP_TIMEOUT: return "timeout";
  }
  return "?";
}

Json percentiles(const tdswitch_msg_Percentiles& p) {
  return {{"min_ns", p.min_ns}, {"median_ns", p.median_ns}, {"p99_ns", p.p99_ns}, {"max_ns", p.max_ns}};
}

Json to_json(const tdswitch_msg_EpisodeStart& s) {
  Json env = Json::array();
  for (std::uint32_t i = 0; i < s.environment._length; ++i)
    env.push_back({{"name", str(s.environment._buffer[i].name)}, {"value", s.environment._buffer[i].value}});
  Json learning = Json::array();
  for (std::uint32_t i = 0; i < s.learning._length; ++i)
    learning.push_back({{"agent", str(s.learning._buffer[i].agent)}, {"learning_on", s.learning._buffer[i].learning_on}});
  return {{"run", str(s.run)}, {"episode", s.episode}, {"environment", env},
          {"environment_changed", s.environment_changed}, {"learning", learning}};
}

Json to_json(const tdswitch_msg_AgentObservation& s) {
  Json obs = Json::array();
  for (std::uint32_t i = 0; i < s.observation._length; ++i) obs.push_back(s.observation._buffer[i]);
  return {{"agent", str(s.agent)}, {"run", str(s.run)},   {"episode", s.episode},    {"step", s.step},
          {"status", status_name(s.status)}, {"observation", obs}, {"reward", s.reward}};
}

Json to_json(const tdswitch_msg_AgentCommand& s) {
  return {{"agent", str(s.agent)}, {"run", str(s.run)}, {"episode", s.episode},
          {"step", s.step},        {"action", s.action}, {"td", s.td}};
}

Json to_json(const tdswitch_msg_EpisodeReport& s) {
  return {{"agent", str(s.agent)},     {"run", str(s.run)},         {"episode", s.episode},
          {"td_mean", s.td_mean},      {"td_std", s.td_std},        {"td_count", s.td_count},
          {"episode_return", s.episode_return}, {"steps", s.steps}, {"outcome", str(s.outcome)},
          {"success", s.success},      {"learning_on", s.learning_on}};
}

Json to_json(const tdswitch_msg_SwitchDecision& s) {
  return {{"agent", str(s.agent)},          {"run", str(s.run)},           {"episode", s.episode},
          {"learning_on", s.learning_on},   {"hlp_output", s.hlp_output},  {"hlp_reward", s.hlp_reward}};
}

Json to_json(const tdswitch_msg_LoopStats& s) {
  return {{"participant", str(s.participant)},
          {"run", str(s.run)},
          {"process", str(s.process)},
          {"pid", s.pid},
          {"nominal_period_ns", s.nominal_period_ns},
          {"iterations", s.iterations},
          {"period", percentiles(s.period)},
          {"lateness", percentiles(s.lateness)},
          {"exec", percentiles(s.exec)},
          {"missed_periods", s.missed_periods},
          {"deadline_misses", s.deadline_misses},
          {"dropped",
           {{"invalid", s.dropped.invalid},
            {"wrong_run", s.dropped.wrong_run},
            {"stale", s.dropped.stale},
            {"future", s.dropped.future},
            {"duplicate", s.dropped.duplicate},
            {"unknown_agent", s.dropped.unknown_agent},
            {"foreign_writer", s.dropped.foreign_writer}}}};
}

Json to_json(const tdswitch_msg_EpisodeResult& s) {
  return {{"agent", str(s.agent)},          {"run", str(s.run)},
          {"episode", s.episode},           {"outcome", str(s.outcome)},
          {"success", s.success},           {"success_ratio", s.success_ratio},
          {"episode_return", s.episode_return}, {"steps", s.steps},
          {"learning_on", s.learning_on},   {"td_mean", s.td_mean},
          {"td_std", s.td_std}};
}

// The instance key, episode and step of each type, for filters and rates.
std::string key_of(const tdswitch_msg_EpisodeStart& s) { return str(s.run); }
std::string key_of(const tdswitch_msg_LoopStats& s) { return str(s.participant); }
template <class T>
std::string key_of(const T& s) { return str(s.agent); }

template <class T>
std::int64_t episode_of(const T& s) { return s.episode; }
inline std::int64_t episode_of(const tdswitch_msg_LoopStats&) { return -1; }

template <class T>
std::int64_t step_of(const T&) { return -1; }
inline std::int64_t step_of(const tdswitch_msg_AgentObservation& s) { return s.step; }
inline std::int64_t step_of(const tdswitch_msg_AgentCommand& s) { return s.step; }

template <class T>
class TapOf final : public Tap {
 public:
  TapOf(const runtime::Participant& participant, const runtime::Subscriber& subscriber)
      : topic_(runtime::make_topic<T>(participant)),
        reader_(subscriber, topic_, monitor_reader_qos(runtime::TopicTraits<T>::kind)) {}

  std::size_t take(const std::function<void(const TapSample&)>& on_sample) override {
    return reader_.take_each([&](const T& s, const dds_sample_info_t& info) {
      TapSample t{to_json(s), info.source_timestamp, key_of(s), episode_of(s), step_of(s)};
      on_sample(t);
    });
  }
  dds_entity_t read_condition() const override { return reader_.read_condition(); }
  TopicKind kind() const override { return runtime::TopicTraits<T>::kind; }

 private:
  runtime::Topic<T> topic_;
  runtime::Reader<T> reader_;
};

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return std::tolower(c); });
  return out;
}

}  // namespace

std::string_view short_name(TopicKind kind) { return runtime::topic_name(kind).substr(std::string_view("tdswitch_").size()); }

std::optional<TopicKind> find_topic(std::string_view name) {
  const std::string wanted = lower(name);
  for (const TopicKind kind : runtime::kAllTopicKinds)
    if (wanted == lower(short_name(kind)) || wanted == lower(runtime::topic_name(kind))) return kind;
  return std::nullopt;
}

std::string known_topics() {
  std::string out;
  for (const TopicKind kind : runtime::kAllTopicKinds) out += (out.empty() ? "" : ", ") + std::string(short_name(kind));
  return out;
}

Json prototype(TopicKind kind) {
  switch (kind) {
    case TopicKind::kEpisodeStart: return to_json(tdswitch_msg_EpisodeStart{});
    case TopicKind::kAgentObservation: return to_json(tdswitch_msg_AgentObservation{});
    case TopicKind::kAgentCommand: return to_json(tdswitch_msg_AgentCommand{});
    case TopicKind::kEpisodeReport: return to_json(tdswitch_msg_EpisodeReport{});
    case TopicKind::kSwitchDecision: return to_json(tdswitch_msg_SwitchDecision{});
    case TopicKind::kLoopStats: return to_json(tdswitch_msg_LoopStats{});
    case TopicKind::kEpisodeResult: return to_json(tdswitch_msg_EpisodeResult{});
  }
  return Json::object();
}

runtime::Qos monitor_reader_qos(TopicKind kind) {
  runtime::QosProfile p = runtime::topic_profile(kind);  // lockstep: no deadline requested
  if (kind == TopicKind::kAgentObservation || kind == TopicKind::kAgentCommand) p.reliable = false;
  p.depth = std::max(p.depth, 32);
  return runtime::make_qos(p);
}

std::unique_ptr<Tap> make_tap(const runtime::Participant& participant, const runtime::Subscriber& subscriber,
                              TopicKind kind) {
  switch (kind) {
    case TopicKind::kEpisodeStart: return std::make_unique<TapOf<tdswitch_msg_EpisodeStart>>(participant, subscriber);
    case TopicKind::kAgentObservation:
      return std::make_unique<TapOf<tdswitch_msg_AgentObservation>>(participant, subscriber);
    case TopicKind::kAgentCommand: return std::make_unique<TapOf<tdswitch_msg_AgentCommand>>(participant, subscriber);
    case TopicKind::kEpisodeReport: return std::make_unique<TapOf<tdswitch_msg_EpisodeReport>>(participant, subscriber);
    case TopicKind::kSwitchDecision:
      return std::make_unique<TapOf<tdswitch_msg_SwitchDecision>>(participant, subscriber);
    case TopicKind::kLoopStats: return std::make_unique<TapOf<tdswitch_msg_LoopStats>>(participant, subscriber);
    case TopicKind::kEpisodeResult: return std::make_unique<TapOf<tdswitch_msg_EpisodeResult>>(participant, subscriber);
  }
  throw std::invalid_argument("make_tap: unknown topic kind");
}

}  // namespace tdswitch::monitor
