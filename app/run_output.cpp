#include "app/run_output.hpp"

#include <algorithm>

#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <stdexcept>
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

std::atomic<int>& stop_signal() {
  static std::atomic<int> signal{0};
  return signal;
}

namespace {

std::string fnv1a_hex(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (const unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return fmt::format("{:016x}", h);
}

// Inside `dir` (or equal to it), by path after resolving what exists of it.
bool inside(const std::filesystem::path& file, const std::filesystem::path& dir) {
  const auto f = std::filesystem::weakly_canonical(std::filesystem::absolute(file));
  const auto d = std::filesystem::weakly_canonical(std::filesystem::absolute(dir));
  auto fi = f.begin();
  for (auto di = d.begin(); di != d.end(); ++di, ++fi) {
    if (di->empty()) continue;  // a trailing separator
    if (fi == f.end() || *fi != *di) return false;
  }
  return true;
}

// What a run writes into its folder (and --force removes): nothing else is touched.
constexpr const char* kRunOutputs[] = {"run.json",   "episodes.csv", "summary.json", "summary.failed.json",
                                       "config.yaml", "plot.png",     "policies",     "pretrain",
                                       "switch-train", "logs",        "nodes"};

}  // namespace

RunRecord::RunRecord(const std::filesystem::path& out, bool force, const std::vector<std::filesystem::path>& inputs,
                     const std::string& experiment, const std::string& config_yaml)
    : out_(out), experiment_(experiment), config_hash_(fnv1a_hex(config_yaml)) {
  namespace fs = std::filesystem;
  for (const auto& in : inputs)
    if (!in.empty() && inside(in, out))
      throw std::invalid_argument(fmt::format("--out {}: holds the input '{}', which the run would overwrite; give "
                                              "another output folder", out.string(), in.string()));
  const bool holds_run = fs::exists(out / kFile) || fs::exists(out / "episodes.csv") || fs::exists(out / "summary.json");
  if (holds_run && !force)
    throw std::invalid_argument(fmt::format("--out {}: holds the results of another run; give a new folder, or "
                                            "--force to remove them first", out.string()));
  if (holds_run) {
    std::error_code ec;
    for (const char* name : kRunOutputs) {
      fs::remove_all(out / name, ec);
      if (ec) throw RunError(fmt::format("--force: cannot remove '{}': {}", (out / name).string(), ec.message()));
    }
  }
  prepare_output_folder(out);
  finish("running");
}

void RunRecord::finish(const std::string& status) {
  const nlohmann::json j{{"status", status}, {"experiment", experiment_}, {"config_hash", config_hash_}};
  write_file_atomically(out_ / kFile, j.dump(2) + "\n");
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
