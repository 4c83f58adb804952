#pragma once
// The report of `tdswitch reproduce`: report.md and report.json, one function per section. Each
// section reads the plan's finished runs, returns its Markdown and fills its part of the JSON.
// Everything but the timing section is a function of the runs, so a resumed reproduction reports
// what an uninterrupted one does.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "studies/reproduce_plan.hpp"

namespace tdswitch::studies {

struct ReproduceReport {
  std::string markdown;
  nlohmann::json json;
};

// Every section in order, the timing section last.
ReproduceReport make_reproduce_report(const ReproducePlan& plan, const ExecutionRecord& execution);

// The sections, in the report's order. The title and the plan:
std::string reproduce_header_section(const ReproducePlan& plan, nlohmann::json& report);
// Hallway (docs/design.md 5, with the paper's Figs. 4-6):
std::string hallway_pretraining_section(const ReproducePlan& plan, nlohmann::json& report);
std::string hallway_switch_training_section(const ReproducePlan& plan, nlohmann::json& report);
std::string hallway_deployment_section(const ReproducePlan& plan, double run_seconds, nlohmann::json& report);
std::string hallway_per_change_section(const ReproducePlan& plan, nlohmann::json& report);
// Territory (with the paper's Fig. 7):
std::string territory_pretraining_section(const ReproducePlan& plan, nlohmann::json& report);
std::string territory_fig7_section(const ReproducePlan& plan, nlohmann::json& report);
std::string territory_deployment_section(const ReproducePlan& plan, double run_seconds, nlohmann::json& report);
std::string figures_section();
// How long the runs and the tables took, now and over every invocation on the folder.
std::string timing_section(const ReproducePlan& plan, const ExecutionRecord& execution, double report_seconds,
                           nlohmann::json& report);

// Parts of the hallway deployment section, given the cross-LLP scores (score_cross_evaluation):
// the table rows' labels in the plan's order (each mode the scores hold, the multi-LLP switch and
// the variants after `learned`),
std::vector<std::string> hallway_deployment_groups(const std::vector<std::string>& modes,
                                                   const std::vector<SwitchVariant>& variants,
                                                   const nlohmann::json& overall);
// one deployment table (a schedule's summary or the overall one; a group it lacks has no row),
std::string hallway_deployment_table(const nlohmann::json& table, const std::vector<std::string>& groups);
// and the mean success per LLP and group.
std::string hallway_per_llp_table(const nlohmann::json& per_llp, const std::vector<std::int64_t>& llps,
                                  const std::vector<std::string>& groups);

}  // namespace tdswitch::studies
