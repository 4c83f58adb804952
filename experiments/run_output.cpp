#include "experiments/run_output.hpp"

#include <algorithm>

#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <stdexcept>
#include <cstring>
#include <fmt/format.h>
#include <fstream>

namespace tdswitch::experiments {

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

std::string config_hash(const std::string& config_yaml) {
  std::uint64_t h = 1469598103934665603ull;
  for (const unsigned char c : config_yaml) h = (h ^ c) * 1099511628211ull;
  return fmt::format("{:016x}", h);
}

std::optional<RunStatus> read_run_status(const std::filesystem::path& out) {
  const auto path = out / RunRecord::kFile;
  std::ifstream in(path);
  if (!in) return std::nullopt;
  try {
    const auto j = nlohmann::json::parse(in);
    return RunStatus{j.at("status").get<std::string>(), j.at("experiment").get<std::string>(),
                     j.at("config_hash").get<std::string>()};
  } catch (const std::exception& e) {
    throw RunError(fmt::format("'{}' does not parse: {}", path.string(), e.what()));
  }
}

namespace {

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
                                       "switch-train", "logs",        "nodes",
                                       "checkpoints"};

}  // namespace

RunRecord::RunRecord(const std::filesystem::path& out, bool force, const std::vector<std::filesystem::path>& inputs,
                     const std::string& experiment, const std::string& config_yaml)
    : out_(out), experiment_(experiment), config_hash_(config_hash(config_yaml)) {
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

RunRecord::RunRecord(Resume, const std::filesystem::path& out, const std::string& experiment,
                     const std::string& config_yaml)
    : out_(out), experiment_(experiment), config_hash_(config_hash(config_yaml)) {
  check_resume(out, experiment, config_yaml);
  finish("running");
}

void RunRecord::check_resume(const std::filesystem::path& out, const std::string& experiment,
                             const std::string& config_yaml) {
  const std::string hash = config_hash(config_yaml);
  const auto status = read_run_status(out);
  if (!status)
    throw std::invalid_argument(fmt::format("--resume {}: no {} there: not the folder of a run", out.string(), kFile));
  if (status->experiment != experiment)
    throw std::invalid_argument(fmt::format("--resume {}: holds a run of '{}', not '{}'", out.string(),
                                            status->experiment, experiment));
  if (status->config_hash != hash)
    throw std::invalid_argument(fmt::format(
        "--resume {}: the configuration differs from the run's (config hash {}, the run's is {}); give the "
        "options of the original run (its effective configuration is {})",
        out.string(), hash, status->config_hash, (out / "config.yaml").string()));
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
                        const std::string& status, const nlohmann::json& dropped, const std::string& error) {
  const auto path = node_summary_path(out, role);
  std::error_code ec;
  std::filesystem::create_directories(path.parent_path(), ec);
  nlohmann::json j{{"role", role}, {"run", run}, {"status", status}, {"dropped", dropped}};
  if (!error.empty()) j["error"] = error;
  write_file_atomically(path, j.dump(2) + "\n");
}

EpisodeCsv::EpisodeCsv(const std::filesystem::path& path, std::vector<std::string> agent_names,
                       std::vector<std::string> environment_names, std::optional<std::size_t> keep_rows)
    : path_(path.string()), agent_names_(std::move(agent_names)), environment_names_(std::move(environment_names)) {
  std::string header =
      "episode,agent,learning_on,td_mean,td_std,td_count,return,steps,outcome,success,success_ratio";
  for (const auto& e : environment_names_) header += "," + e;
  header += ",hlp_output,hlp_reward\n";
  if (keep_rows) {
    // Resumed: keep the header and the rows up to the checkpoint's episode; a row half written by
    // a killed run, and the rows played after the checkpoint, are cut.
    std::ifstream in(path_, std::ios::binary);
    if (!in) throw RunError(fmt::format("--resume: cannot read '{}'", path_));
    std::string line;
    std::uintmax_t keep = 0;
    if (!std::getline(in, line) || line + "\n" != header)
      throw RunError(fmt::format("--resume: '{}' does not start with the header of this run", path_));
    keep = header.size();
    for (std::size_t row = 0; row < *keep_rows; ++row) {
      if (!std::getline(in, line) || in.eof())
        throw RunError(fmt::format("--resume: '{}' holds {} complete rows, the checkpoint needs {}", path_, row,
                                   *keep_rows));
      keep += line.size() + 1;
    }
    in.close();
    std::error_code ec;
    std::filesystem::resize_file(path, keep, ec);
    if (ec) throw RunError(fmt::format("--resume: cannot cut '{}': {}", path_, ec.message()));
    file_ = std::fopen(path_.c_str(), "a");
    if (!file_) throw RunError(fmt::format("cannot write '{}': {}", path_, std::strerror(errno)));
    return;
  }
  file_ = std::fopen(path_.c_str(), "w");
  if (!file_) throw RunError(fmt::format("cannot write '{}': {}", path_, std::strerror(errno)));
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

}  // namespace tdswitch::experiments
