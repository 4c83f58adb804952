#include "app/run_output.hpp"

#include <algorithm>

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fmt/format.h>
#include <fstream>

namespace tdswitch::app {

void prepare_output_folder(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw RunError(fmt::format("cannot create output folder '{}': {}", dir.string(), ec.message()));
  if (!std::filesystem::is_directory(dir)) throw RunError(fmt::format("output folder '{}' is not a folder", dir.string()));
  if (::access(dir.c_str(), W_OK) != 0)
    throw RunError(fmt::format("cannot write to output folder '{}': {}", dir.string(), std::strerror(errno)));
}

void write_file_atomically(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path tmp = path.string() + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) {
      std::filesystem::remove(tmp);
      throw RunError(fmt::format("cannot write '{}'", path.string()));
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp);
    throw RunError(fmt::format("cannot write '{}': {}", path.string(), ec.message()));
  }
}

std::filesystem::path node_summary_path(const std::filesystem::path& out, const std::string& role) {
  std::string name = role;
  std::replace(name.begin(), name.end(), '/', '-');
  return out / "nodes" / (name + ".json");
}

void write_node_summary(const std::filesystem::path& out, const std::string& role, const std::string& run,
                        const std::string& status, const nlohmann::json& dropped) {
  const auto path = node_summary_path(out, role);
  std::error_code ec;
  std::filesystem::create_directories(path.parent_path(), ec);
  const nlohmann::json j{{"role", role}, {"run", run}, {"status", status}, {"dropped", dropped}};
  write_file_atomically(path, j.dump(2) + "\n");
}

EpisodeCsv::EpisodeCsv(const std::filesystem::path& path, std::vector<std::string> agent_names,
                       std::vector<std::string> environment_names)
    : path_(path.string()), agent_names_(std::move(agent_names)), environment_names_(std::move(environment_names)) {
  file_ = std::fopen(path_.c_str(), "w");
  if (!file_) throw RunError(fmt::format("cannot write '{}': {}", path_, std::strerror(errno)));
  std::string header =
      "episode,agent,learning_on,td_mean,td_std,td_count,return,steps,outcome,success,success_ratio";
  for (const auto& e : environment_names_) header += "," + e;
  header += ",hlp_output,hlp_reward\n";
  std::fputs(header.c_str(), file_);
  std::fflush(file_);
}

EpisodeCsv::~EpisodeCsv() {
  if (file_) std::fclose(file_);
}

void EpisodeCsv::write(std::span<const plant::EpisodeRecord> records) {
  for (const auto& r : records) {
    line_.clear();
    fmt::format_to(std::back_inserter(line_), "{},{},{},{:.9g},{:.9g},{},{:.9g},{},{},{},{:.4g}", r.episode,
                   agent_names_[r.agent], r.learning_on ? 1 : 0, r.td.mean, r.td.std, r.td.count, r.episode_return,
                   r.steps, plant::outcome_name(r.outcome), r.success ? 1 : 0, r.success_ratio);
    for (const auto& name : environment_names_) fmt::format_to(std::back_inserter(line_), ",{:.9g}", r.environment->get(name));
    fmt::format_to(std::back_inserter(line_), ",{:.9g},{:.9g}\n", r.hlp_output, r.hlp_reward);
    std::fputs(line_.c_str(), file_);
  }
  if (std::fflush(file_) != 0) throw RunError(fmt::format("cannot write '{}': {}", path_, std::strerror(errno)));
}

}  // namespace tdswitch::app
