// tdswitch: the in-process experiments. `tdswitch run NAME --out DIR [options]`,
// `tdswitch evaluate`, `tdswitch reproduce --out DIR`, `tdswitch config`, `tdswitch export --fll FILE`
// (studies/tdswitch_commands.hpp has one class per subcommand).
#include <CLI/CLI.hpp>

#include "assembly/cli.hpp"
#include "runtime/stop_signal.hpp"
#include "studies/sweep_command.hpp"
#include "studies/tdswitch_commands.hpp"

using namespace tdswitch;

int main(int argc, char** argv) {
  CLI::App cli{"tdswitch: hierarchical reinforcement learning with a learning switch (in-process experiments)"};
  cli.require_subcommand(1);
  studies::RunCommand run(cli);
  studies::EvaluateCommand evaluate(cli);
  studies::ReproduceCommand reproduce(cli);
  studies::ConfigCommand config(cli);
  studies::ExportCommand export_fll(cli);
  studies::SweepCommand sweep(cli);

  return assembly::run_tool("tdswitch", cli, argc, argv, [&] {
    if (config.parsed()) return config.execute();
    if (export_fll.parsed()) return export_fll.execute();
    if (reproduce.parsed()) return reproduce.execute();
    if (evaluate.parsed()) return evaluate.execute();
    // run: SIGINT/SIGTERM end the run after the current episode; what is finished stays, run.json
    // says "interrupted" (a second signal kills at once). The run takes the stop request as a
    // std::stop_token (experiments/ cannot include runtime/); a sweep task stops as `run` does (a
    // Slurm job at its time limit).
    const runtime::StopSignal stop;
    if (sweep.parsed()) return sweep.execute(stop.token().stop_token());
    return run.execute(stop.token().stop_token());
  });
}
