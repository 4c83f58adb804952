#pragma once
// The figures of a run or a reproduction, drawn by a plot program beside this executable
// (tdswitch-plot, tdswitch-plot-report).
#include <filesystem>
#include <string>

namespace tdswitch::experiments {

// Runs the program `tool` (a file name beside this executable) on `out` and waits for it; throws
// RunError naming `what` (e.g. "--plot") when it cannot start or fails.
void run_plot_tool(const std::string& tool, const std::filesystem::path& out, const std::string& what);
// --plot: tdswitch-plot on the run folder `out`.
inline void run_plot(const std::filesystem::path& out) { run_plot_tool("tdswitch-plot", out, "--plot"); }

}  // namespace tdswitch::experiments
