#include "experiments/plotting.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>
#include <string>
#include <vector>

#include "experiments/run_output.hpp"

extern char** environ;

namespace tdswitch::experiments {

void run_plot_tool(const std::string& name, const std::filesystem::path& out, const std::string& what) {
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe");
  const std::string tool = (self.parent_path() / name).string();
  const std::string dir = out.string();
  std::vector<char*> argv{const_cast<char*>(tool.c_str()), const_cast<char*>(dir.c_str()), nullptr};
  pid_t pid = 0;
  if (::posix_spawn(&pid, tool.c_str(), nullptr, nullptr, argv.data(), environ) != 0)
    throw RunError(fmt::format("{}: cannot start '{}'", what, tool));
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw RunError(fmt::format("{}: '{}' failed (exit status {})", what, tool, WEXITSTATUS(status)));
}

}  // namespace tdswitch::experiments
