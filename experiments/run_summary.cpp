#include "experiments/run_summary.hpp"

#include <fstream>
#include <type_traits>

#include "experiments/run_output.hpp"

namespace tdswitch::experiments {

using nlohmann::json;

SummaryError::SummaryError(std::string field_path, std::string what_is_wrong)
    : std::runtime_error(field_path.empty() ? what_is_wrong : field_path + ": " + what_is_wrong),
      field(std::move(field_path)),
      problem(std::move(what_is_wrong)) {}

namespace {

SummaryError mistyped(const std::string& field, const char* wanted, const json& v) {
  return SummaryError(field, std::string(wanted) + " expected, found " + v.type_name());
}

// `v`, the value of `field`, as a T: refused when it has another JSON type (a 0.5 is no integer).
template <class T>
T as(const json& v, const std::string& field) {
  if constexpr (std::is_integral_v<T>) {
    if (!v.is_number_integer()) throw mistyped(field, "an integer", v);
    if (std::is_unsigned_v<T> && !v.is_number_unsigned()) throw SummaryError(field, "a non-negative integer expected");
    return v.get<T>();
  } else if constexpr (std::is_floating_point_v<T>) {
    if (!v.is_number()) throw mistyped(field, "a number", v);
    return v.get<T>();
  } else if constexpr (std::is_same_v<T, std::string>) {
    if (!v.is_string()) throw mistyped(field, "a string", v);
    return v.get<std::string>();
  } else {  // one of the summary's objects: its own from_json names the field within it
    if (!v.is_object()) throw mistyped(field, "an object", v);
    T out;
    try {
      from_json(v, out);
    } catch (const SummaryError& e) {
      throw SummaryError(field + "." + e.field, e.problem);
    }
    return out;
  }
}

const json& member(const json& j, const std::string& key) {
  const auto it = j.find(key);
  if (it == j.end()) throw SummaryError(key, "missing");
  return *it;
}

template <class T>
void read(const json& j, const std::string& key, T& out) {
  out = as<T>(member(j, key), key);
}
template <class T>
void read(const json& j, const std::string& key, std::optional<T>& out) {
  const json& v = member(j, key);
  out = v.is_null() ? std::nullopt : std::optional<T>(as<T>(v, key));
}
template <class T>
void read(const json& j, const std::string& key, std::vector<T>& out) {
  const json& v = member(j, key);
  if (!v.is_array()) throw mistyped(key, "an array", v);
  out.clear();
  for (size_t i = 0; i < v.size(); ++i) out.push_back(as<T>(v[i], key + "[" + std::to_string(i) + "]"));
}
template <class T>
void read(const json& j, const std::string& key, std::map<std::string, T>& out) {
  const json& v = member(j, key);
  if (!v.is_object()) throw mistyped(key, "an object", v);
  out.clear();
  for (const auto& [name, value] : v.items()) out.emplace(name, as<T>(value, key + "." + name));
}
// A field that older summaries lack: `fallback` when it is missing.
template <class T>
void read_or(const json& j, const std::string& key, T& out, T fallback) {
  if (j.contains(key)) read(j, key, out);
  else out = std::move(fallback);
}

json optional_json(const auto& v) { return v ? json(*v) : json(nullptr); }

// The keys that RunSummary types; every other one is kept in `sections`.
constexpr const char* kTypedKeys[] = {"experiment", "seed",   "episodes", "wall_time_s", "agent_steps",
                                      "agent_steps_per_s", "agents", "team", "changes"};

}  // namespace

void to_json(json& j, const AgentChangeSummary& s) {
  j = {{"first_failure", optional_json(s.first_failure)},
       {"first_learning", optional_json(s.first_learning)},
       {"episodes_until_learning_on", optional_json(s.episodes_until_learning_on)},
       {"learning_episodes", s.learning_episodes},
       {"segment_success", s.segment_success},
       {"last100_success", s.last100_success},
       {"last100_learning_episodes", s.last100_learning_episodes},
       {"last100_greedy_success", optional_json(s.last100_greedy_success)},
       {"last100_learning_success", optional_json(s.last100_learning_success)},
       {"last20_learning_episodes", s.last20_learning_episodes},
       {"recovered_episode", optional_json(s.recovered_episode)},
       {"episodes_until_recovered", optional_json(s.episodes_until_recovered)}};
}

void from_json(const json& j, AgentChangeSummary& s) {
  read(j, "first_failure", s.first_failure);
  read(j, "first_learning", s.first_learning);
  read(j, "episodes_until_learning_on", s.episodes_until_learning_on);
  read(j, "learning_episodes", s.learning_episodes);
  read(j, "segment_success", s.segment_success);
  read(j, "last100_success", s.last100_success);
  read_or(j, "last100_learning_episodes", s.last100_learning_episodes, 0);
  read_or(j, "last100_greedy_success", s.last100_greedy_success, {});
  read_or(j, "last100_learning_success", s.last100_learning_success, {});
  read_or(j, "last20_learning_episodes", s.last20_learning_episodes, 0);
  read(j, "recovered_episode", s.recovered_episode);
  read(j, "episodes_until_recovered", s.episodes_until_recovered);
}

void to_json(json& j, const ChangeSummary& s) {
  j = {{"episode", s.episode}, {"segment_end", s.segment_end}, {"agents", s.agents}};
  if (!s.environment.empty()) j["environment"] = s.environment;
}

void from_json(const json& j, ChangeSummary& s) {
  read(j, "episode", s.episode);
  read(j, "segment_end", s.segment_end);
  read_or(j, "environment", s.environment, {});
  read(j, "agents", s.agents);
}

void to_json(json& j, const ReviewSummary& s) { j = {{"kept", s.kept}, {"undone", s.undone}}; }

void from_json(const json& j, ReviewSummary& s) {
  read(j, "kept", s.kept);
  read(j, "undone", s.undone);
}

void to_json(json& j, const AgentSummary& s) {
  j = {{"episodes", s.episodes},
       {"learning_episodes", s.learning_episodes},
       {"success_overall", s.success_overall},
       {"final_success_ratio", s.final_success_ratio}};
  if (s.learning_spans_reviewed) j["learning_spans_reviewed"] = *s.learning_spans_reviewed;
}

void from_json(const json& j, AgentSummary& s) {
  read(j, "episodes", s.episodes);
  read(j, "learning_episodes", s.learning_episodes);
  read(j, "success_overall", s.success_overall);
  read(j, "final_success_ratio", s.final_success_ratio);
  s.learning_spans_reviewed.reset();
  if (j.contains("learning_spans_reviewed")) read(j, "learning_spans_reviewed", s.learning_spans_reviewed);
}

void to_json(json& j, const TeamSummary& s) {
  j = {{"episodes", s.episodes}, {"learning_episodes", s.learning_episodes}, {"success_overall", s.success_overall}};
}

void from_json(const json& j, TeamSummary& s) {
  read(j, "episodes", s.episodes);
  read(j, "learning_episodes", s.learning_episodes);
  read(j, "success_overall", s.success_overall);
}

void to_json(json& j, const RunSummary& s) {
  j = s.sections.is_object() ? s.sections : json::object();
  j["experiment"] = s.experiment;
  j["seed"] = s.seed;
  j["episodes"] = s.episodes;
  j["wall_time_s"] = s.wall_time_s;
  j["agent_steps"] = s.agent_steps;
  j["agent_steps_per_s"] = s.agent_steps_per_s;
  j["agents"] = s.agents;
  j["team"] = s.team;
  j["changes"] = s.changes;
}

void from_json(const json& j, RunSummary& s) {
  if (!j.is_object()) throw mistyped("", "an object", j);
  read(j, "experiment", s.experiment);
  read(j, "seed", s.seed);
  read(j, "episodes", s.episodes);
  read(j, "wall_time_s", s.wall_time_s);
  read(j, "agent_steps", s.agent_steps);
  read(j, "agent_steps_per_s", s.agent_steps_per_s);
  read(j, "agents", s.agents);
  read(j, "team", s.team);
  read(j, "changes", s.changes);
  s.sections = j;
  for (const char* key : kTypedKeys) s.sections.erase(key);
}

RunSummary read_run_summary(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw SummaryError("", "cannot read " + file.string());
  const json j = json::parse(in, nullptr, false);
  if (j.is_discarded()) throw SummaryError("", file.string() + " is not valid JSON");
  try {
    return j.get<RunSummary>();
  } catch (const SummaryError& e) {
    throw SummaryError(e.field, e.problem + " (" + file.string() + ")");
  }
}

void write_run_summary(const std::filesystem::path& file, const RunSummary& summary) {
  write_file_atomically(file, json(summary).dump(2) + "\n");
}

}  // namespace tdswitch::experiments
