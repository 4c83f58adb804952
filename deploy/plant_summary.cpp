#include "deploy/plant_summary.hpp"

namespace tdswitch::deploy {

nlohmann::json merge_plant_summary(nlohmann::json summary, const PlantSummaryInput& in) {
  if (!in.error.empty() || !summary.is_object()) summary = nlohmann::json::object();
  const PortCounters& c = in.counters;
  summary["dds"] = {{"run", in.run},
                    {"domain", in.domain},
                    {"pace", in.pace},
                    {"steps", c.steps},
                    {"dropped_stale", c.drops.stale_total()},
                    {"dropped_invalid", c.drops.invalid},
                    {"dropped", c.drops.to_json()},
                    {"resent_observations", c.resent}};
  if (const auto w = summary.find("wall_time_s"); w != summary.end() && w->is_number() && w->get<double>() > 0)
    summary["exchanges_per_s"] = static_cast<double>(c.steps) / w->get<double>();
  if (in.pace == "realtime") {
    const runtime::TickStatistics& t = in.ticks;
    const auto us = [](const runtime::LoopPercentiles& p) {
      return nlohmann::json{{"min", p.min_ns / 1e3}, {"median", p.median_ns / 1e3}, {"p99", p.p99_ns / 1e3},
                            {"max", p.max_ns / 1e3}, {"mean", p.mean_ns / 1e3}};
    };
    summary["realtime"] = {{"period_s", in.period_s},
                           {"ticks", t.ticks},
                           {"deadline_misses", c.deadline_misses},
                           {"missed_periods", c.missed_periods},
                           {"lateness_median_us", t.lateness.median_ns / 1e3},
                           {"lateness_p99_us", t.lateness.p99_ns / 1e3},
                           {"lateness_max_us", t.lateness.max_ns / 1e3},
                           {"round_trip_median_us", t.round_trip.median_ns / 1e3},
                           {"round_trip_p99_us", t.round_trip.p99_ns / 1e3},
                           {"round_trip_max_us", t.round_trip.max_ns / 1e3},
                           {"period_us", us(t.period)},
                           {"lateness_us", us(t.lateness)},
                           {"exec_us", us(t.exec)},
                           {"round_trip_us", us(t.round_trip)},
                           {"percentiles_over_last_ticks", runtime::LoopRecorder::kDefaultWindow},
                           {"cpus", in.cpus.empty() ? "not pinned" : in.cpus}};
    nlohmann::json misses = nlohmann::json::array();
    for (const runtime::LoopMiss& m : in.misses)
      misses.push_back({{"kind", m.kind == runtime::LoopMiss::Kind::kDeadline ? "deadline" : "period"},
                        {"at_ns", m.at_ns},
                        {"span_ns", m.span_ns}});
    summary["realtime"]["misses"] = std::move(misses);
  }
  if (!in.error.empty()) summary["error"] = in.error;
  return summary;
}

}  // namespace tdswitch::deploy
