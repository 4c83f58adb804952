#pragma once
// What tdswitch-plant adds to summary.json: what only the transport knows (the "dds" counters and,
// in real time, the "realtime" tick statistics). After a failure there is no summary of the run:
// the counters and the error go into a fresh one (summary.failed.json), so that a failed run says
// how far it came. Pure: no DDS, no files.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "deploy/dds_ports.hpp"
#include "runtime/timing_series.hpp"

namespace tdswitch::deploy {

struct PlantSummaryInput {
  std::string run;
  int domain = 0;
  std::string pace;  // "lockstep" or "realtime"
  PortCounters counters;
  double period_s = 0.0;
  runtime::TickStatistics ticks;  // real time only
  std::string cpus;  // empty: not pinned
  std::string error;  // empty: the run completed
  std::vector<runtime::LoopMiss> misses;  // real time: the first LoopRecorder::kMaxMisses, with times
};

// `summary`: the run's summary.json (ignored after a failure). Returns it with "dds", with
// "exchanges_per_s" (plant exchanges over the summary's wall_time_s), "realtime" when pace is
// realtime (its "misses": kind, at_ns on CLOCK_MONOTONIC, span_ns; see runtime::LoopMiss), and
// "error" after a failure.
nlohmann::json merge_plant_summary(nlohmann::json summary, const PlantSummaryInput& in);

}  // namespace tdswitch::deploy
