#include "experiments/plotting.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>
#include <string>
#include <vector>

#include "experiments/run_output.hpp"

extern char** environ;

namespace tdswitch::app {

void run_plot(const std::filesystem::path& out) {
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe");
  const std::string tool = (self.parent_path() / "tdswitch-plot").string();
  const std::string dir = out.string();
  std::vector<char*> argv{const_cast<char*>(tool.c_str()), const_cast<char*>(dir.c_str()), nullptr};
  pid_t pid = 0;
  if (::posix_spawn(&pid, tool.c_str(), nullptr, nullptr, argv.data(), environ) != 0)
    throw RunError(fmt::format("--plot: cannot start '{}'", tool));
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw RunError(fmt::format("--plot: '{}' failed (exit status {})", tool, WEXITSTATUS(status)));
}

}  // namespace tdswitch::app
