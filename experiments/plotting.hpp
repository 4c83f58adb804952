#pragma once
// --plot: the run's figures, by the tdswitch-plot program beside this executable.
#include <filesystem>

namespace tdswitch::app {

// Runs tdswitch-plot on `out` and waits for it; throws RunError when it cannot start or fails.
void run_plot(const std::filesystem::path& out);

}  // namespace tdswitch::app
