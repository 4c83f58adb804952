// `tdswitch reproduce`: the plan (studies/reproduce_plan), its executor (here) and the report
// (studies/reproduce_report).
#include "studies/reproduce.hpp"

#include <algorithm>
#include <chrono>
#include <fmt/format.h>
#include <utility>

#include "experiments/plotting.hpp"
#include "experiments/run_output.hpp"
#include "studies/reproduce_metrics.hpp"
#include "studies/reproduce_plan.hpp"
#include "studies/reproduce_report.hpp"
#include "studies/sweep_studies.hpp"

namespace tdswitch::studies {

using experiments::write_file_atomically;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

void write_report(const fs::path& out, const ReproduceReport& report) {
  write_file_atomically(out / "report.json", report.json.dump(2) + "\n");
  write_file_atomically(out / "report.md", report.markdown);
}

}  // namespace

void write_reproduce_report(const ReproducePlan& plan, const ExecutionRecord& execution, const ReproduceRequest& r) {
  ReproduceReport report = make_reproduce_report(plan, execution);
  write_report(plan.out, report);
  if (r.figures) {
    const auto t0 = Clock::now();
    experiments::run_plot_tool("tdswitch-plot-report", plan.out, "reproduce");
    const double s = seconds_since(t0);
    report.json["timing"]["figures_seconds"] = s;
    report.markdown += fmt::format("Figures: {:.1f} s.\n", s);
    write_report(plan.out, report);
  }
  if (!r.quiet)
    fmt::print(stderr, "reproduce: wrote {} and {}\n", (plan.out / "report.md").string(), (plan.out / "report.json").string());
}

void run_reproduce(const ReproduceRequest& r) {
  run_and_collect_locally(reproduce_sweep(r, this_executable()), r.jobs, r.quiet, "reproduce");
}

}  // namespace tdswitch::studies
