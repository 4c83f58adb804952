#pragma once
// OUT/summary.json as types: what every run of the three protocols writes (the episodes played,
// per agent and for the team, and per environment change), written and read back through
// nlohmann's to_json/from_json. Reading refuses a missing or mistyped field with SummaryError,
// which names the field ("changes[1].agents.runner.segment_success").
//
// The parts that depend on the protocol stay free-form JSON in `sections`: "prerequisites",
// "llps", "calibration", "checkpoints", "scripted_evaluation", "greedy_evaluation", "validation",
// "validation_screen", and what tdswitch-plant adds ("dds", "realtime", "exchanges_per_s",
// "error"). They are written back as they were read.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace tdswitch::experiments {

struct SummaryError : std::runtime_error {
  SummaryError(std::string field, std::string problem);
  std::string field;    // the path of the field at fault ("" for the whole document)
  std::string problem;  // what is wrong with it
};

// Episodes are 1-based. The tail is a segment's last EvaluationCriteria::tail_episodes (fewer in a
// short segment).
struct AgentChangeSummary {
  std::optional<int> first_failure, first_learning;
  std::optional<int> episodes_until_learning_on;  // first_learning - the change's episode
  int learning_episodes = 0;
  double segment_success = 0;
  double last100_success = 0;  // the tail's success
  // The tail's learning episodes and the success of its greedy and of its learning episodes (none
  // when there are no such episodes). These four are absent in summaries written before them, and
  // read as 0 and none.
  int last100_learning_episodes = 0;
  std::optional<double> last100_greedy_success, last100_learning_success;
  int last20_learning_episodes = 0;  // among the segment's last EvaluationCriteria::stuck_window
  // Where the success ratio is back at EvaluationCriteria::recovered after it fell below it (the
  // change's episode when it never fell; none when it never came back).
  std::optional<int> recovered_episode, episodes_until_recovered;
  bool operator==(const AgentChangeSummary&) const = default;
};

// One environment change and the segment it starts (up to the next change).
struct ChangeSummary {
  int episode = 0, segment_end = 0;
  std::map<std::string, double> environment;  // absent in the JSON when empty
  std::map<std::string, AgentChangeSummary> agents;
  bool operator==(const ChangeSummary&) const = default;
};

struct ReviewSummary {  // the learning spans' review (controllers/span_review)
  std::int64_t kept = 0, undone = 0;
  bool operator==(const ReviewSummary&) const = default;
};

struct AgentSummary {
  int episodes = 0, learning_episodes = 0;
  double success_overall = 0, final_success_ratio = 0;
  std::optional<ReviewSummary> learning_spans_reviewed;  // when the agent reviews its spans
  bool operator==(const AgentSummary&) const = default;
};

// The team's view: a success when every agent succeeded, a learning episode when any agent learned.
struct TeamSummary {
  int episodes = 0, learning_episodes = 0;
  double success_overall = 0;
  bool operator==(const TeamSummary&) const = default;
};

struct RunSummary {
  std::string experiment;
  std::uint64_t seed = 0;
  int episodes = 0;
  double wall_time_s = 0;  // timing: differs from run to run
  std::int64_t agent_steps = 0;
  double agent_steps_per_s = 0;  // timing
  std::map<std::string, AgentSummary> agents;
  TeamSummary team;
  std::vector<ChangeSummary> changes;
  nlohmann::json sections = nlohmann::json::object();  // the free-form parts, by key (see above)
  bool operator==(const RunSummary&) const = default;
};

void to_json(nlohmann::json& j, const AgentChangeSummary& s);
void from_json(const nlohmann::json& j, AgentChangeSummary& s);
void to_json(nlohmann::json& j, const ChangeSummary& s);
void from_json(const nlohmann::json& j, ChangeSummary& s);
void to_json(nlohmann::json& j, const ReviewSummary& s);
void from_json(const nlohmann::json& j, ReviewSummary& s);
void to_json(nlohmann::json& j, const AgentSummary& s);
void from_json(const nlohmann::json& j, AgentSummary& s);
void to_json(nlohmann::json& j, const TeamSummary& s);
void from_json(const nlohmann::json& j, TeamSummary& s);
void to_json(nlohmann::json& j, const RunSummary& s);
void from_json(const nlohmann::json& j, RunSummary& s);

// OUT/summary.json: read (SummaryError naming the file and the field), and written atomically.
RunSummary read_run_summary(const std::filesystem::path& file);
void write_run_summary(const std::filesystem::path& file, const RunSummary& summary);

}  // namespace tdswitch::experiments
