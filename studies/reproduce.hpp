#pragma once
// `tdswitch reproduce --out DIR`: every experiment of docs/design.md 5 for both games, as one plan on
// --jobs threads with one progress bar, and one report of them (docs/results/reproduce.md).
//
// The plan, for N pretraining seeds per game (6 .. 5+N):
//   hallway    the cross-LLP protocol (studies/cross_evaluation): pretraining, 3 switch-training seeds
//              per LLP, deployment on fig6, hard, random500 and every300 with 3 deployment seeds for
//              every switch mode and detector; optionally a switch trained over LLPs 1-3; and two
//              learned-switch variants on the same LLPs and seeds, `learned, TD-only`
//              (configs/td-switch.yaml) and `learned, paper` (configs/paper-switch.yaml)
//   territory  the same protocol on `shifts` (territory-deploy) with learned, off and on, and the
//              Fig. 7 protocol: territory-switch-train with switch.mode learned, off and on per LLP
//              and switch-training seed
// Phases run in order (pretraining, switch training, deployment), each run at most once: a run
// whose folder holds its completion marker for the same request is reused (studies/parallel_runs), so
// an interrupted reproduction resumes, and its report equals an uninterrupted one's.
//
// The plan is studies/reproduce_plan (built from the request, runs nothing), the executor is here,
// and the report is one function per section (studies/reproduce_report; the paper's values are in
// studies/paper_reference.hpp).
//
// Output: DIR/report.md, DIR/report.json (everything but the "timing" object is a function of the
// runs), DIR/figures/*.png (drawn by tdswitch-plot-report, next to this executable), and the runs
// in DIR/hallway/ and DIR/territory/.
#include <filesystem>

namespace tdswitch::studies {

struct ReproduceRequest {
  std::filesystem::path out;
  int seeds = 5;  // pretraining seeds per game: 6 .. 5+seeds
  int jobs = 2;
  bool quick = false;  // a reduced budget (for CI): 1 seed of each kind, shorter training
  bool multi_llp = true;  // also the hallway switch trained over LLPs 1-3 (not with --quick)
  bool figures = true;  // run tdswitch-plot-report
  bool quiet = false;
};

// Throws ConfigError (bad request), RunError (a run or the figures failed). The plan is written into
// OUT/plan and run on the local pool (studies/sweep_studies).
void run_reproduce(const ReproduceRequest& request);

struct ReproducePlan;
struct ExecutionRecord;
// The report of `plan` (every run complete): report.md, report.json and, with request.figures, the
// figures.
void write_reproduce_report(const ReproducePlan& plan, const ExecutionRecord& execution, const ReproduceRequest& request);

}  // namespace tdswitch::studies
