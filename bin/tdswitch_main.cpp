// tdswitch: the in-process experiments. `tdswitch run NAME --out DIR [options]`,
// `tdswitch evaluate`, `tdswitch reproduce --out DIR`, `tdswitch config`, `tdswitch export --fll FILE`
// (studies/tdswitch_commands.hpp has one class per subcommand).
#include <CLI/CLI.hpp>

#include "assembly/cli.hpp"
#include "experiments/run_output.hpp"
#include "runtime/stop_signal.hpp"
#include "studies/sweep_command.hpp"
#include "studies/tdswitch_commands.hpp"

using namespace tdswitch;

int main(int argc, char** argv) {
  CLI::App cli{"tdswitch: hierarchical reinforcement learning with a learning switch (in-process experiments)"};
  cli.require_subcommand(1);
  app::RunCommand run(cli);
  app::EvaluateCommand evaluate(cli);
  app::ReproduceCommand reproduce(cli);
  app::ConfigCommand config(cli);
  app::ExportCommand export_fll(cli);
  app::SweepCommand sweep(cli);

  return app::run_tool("tdswitch", cli, argc, argv, [&] {
    if (config.parsed()) return config.execute();
    if (export_fll.parsed()) return export_fll.execute();
    if (reproduce.parsed()) return reproduce.execute();
    if (evaluate.parsed()) return evaluate.execute();
    // run: SIGINT/SIGTERM end the run after the current episode; what is finished stays, run.json
    // says "interrupted" (a second signal kills at once). The experiments see the stop through
    // stop_signal(), set from the stop signal's watcher thread.
    runtime::StopSignal stop;
    const runtime::StopToken token = stop.token();
    runtime::StopCallback forward(token, [token] { app::stop_signal().store(token.signal_number()); });
    if (sweep.parsed()) return sweep.execute();  // a task stops as `run` does (a Slurm job at its time limit)
    return run.execute();
  });
}
