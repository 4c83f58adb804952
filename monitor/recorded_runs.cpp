#include "monitor/recorded_runs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace tdswitch::monitor {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

std::vector<std::string> split_line(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

// A cell as a number; `name` and `line` name it in the error.
double number(const std::string& cell, const char* column, const std::string& name, std::size_t line) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(cell.c_str(), &end);
  if (cell.empty() || end != cell.c_str() + cell.size() || errno == ERANGE)
    throw BadRunFile(fmt::format("{} line {}: column {}: '{}' is not a number", name, line, column, cell));
  return v;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::invalid_argument("cannot read '" + p.filename().string() + "'");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The columns the page needs, by position in the header.
struct Columns {
  std::size_t episode, agent, learning_on, td_mean, td_std, success_ratio;
  std::vector<std::pair<std::size_t, std::string>> environment;
};

Columns find_columns(const std::vector<std::string>& header, const std::string& name) {
  auto at = [&](const char* column) {
    const auto it = std::find(header.begin(), header.end(), column);
    if (it == header.end()) throw BadRunFile(fmt::format("{} line 1: no column '{}'", name, column));
    return static_cast<std::size_t>(it - header.begin());
  };
  Columns c{at("episode"), at("agent"), at("learning_on"), at("td_mean"), at("td_std"), at("success_ratio"), {}};
  for (std::size_t i = c.success_ratio + 1; i < header.size() && header[i] != "hlp_output"; ++i)
    c.environment.emplace_back(i, header[i]);
  return c;
}

}  // namespace

RecordedRun parse_episodes_csv(const std::string& text, const std::string& name) {
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line)) throw BadRunFile(name + " line 1: empty file, no header");
  const auto header = split_line(line);
  const Columns c = find_columns(header, name);
  RecordedRun run;
  std::vector<double> environment(c.environment.size()), last_environment;
  for (std::size_t at = 2; std::getline(in, line); ++at) {
    if (line.empty()) continue;
    const auto cells = split_line(line);
    if (cells.size() != header.size())
      throw BadRunFile(fmt::format("{} line {}: {} fields, the header has {}", name, at, cells.size(), header.size()));
    EpisodeRow r;
    r.episode = static_cast<std::int64_t>(number(cells[c.episode], "episode", name, at));
    if (r.episode < 1) throw BadRunFile(fmt::format("{} line {}: column episode: not a positive episode", name, at));
    r.learning_on = number(cells[c.learning_on], "learning_on", name, at) != 0;
    r.td_mean = number(cells[c.td_mean], "td_mean", name, at);
    r.td_std = number(cells[c.td_std], "td_std", name, at);
    r.success_ratio = number(cells[c.success_ratio], "success_ratio", name, at);
    const std::string& agent = cells[c.agent];
    auto& rows = run.rows[agent];
    if (rows.empty()) run.agents.push_back(agent);
    if (!rows.empty() && r.episode <= rows.back().episode)
      throw BadRunFile(fmt::format("{} line {}: episode {} of {} after episode {}", name, at, r.episode, agent, rows.back().episode));
    rows.push_back(r);
    run.episodes = std::max(run.episodes, r.episode);
    for (std::size_t k = 0; k < c.environment.size(); ++k)
      environment[k] = number(cells[c.environment[k].first], c.environment[k].second.c_str(), name, at);
    if (environment == last_environment) continue;
    // The first environment, then each change (the first row of the episode that brings it).
    Json values = Json::object();
    for (std::size_t k = 0; k < c.environment.size(); ++k) values[c.environment[k].second] = environment[k];
    run.changes.push_back({{"episode", r.episode}, {"environment", values}});
    last_environment = environment;
  }
  if (run.agents.empty()) throw BadRunFile(name + " line 2: no episodes");
  return run;
}

std::optional<fs::path> inside(const fs::path& root, const std::string& request) {
  const fs::path rel(request);
  if (request.empty() || rel.is_absolute() || request.front() == '/') return std::nullopt;
  for (const auto& part : rel)
    if (part == "..") return std::nullopt;
  std::error_code ec;
  const fs::path real_root = fs::canonical(root, ec);
  if (ec) return std::nullopt;
  const fs::path real = fs::weakly_canonical(real_root / rel, ec);
  if (ec) return std::nullopt;
  const auto [end, _] = std::mismatch(real_root.begin(), real_root.end(), real.begin(), real.end());
  if (end != real_root.end()) return std::nullopt;
  return real;
}

RecordedRuns::RecordedRuns(fs::path root) : root_(std::move(root)) {
  if (!fs::is_directory(root_)) throw std::invalid_argument("--runs " + root_.string() + ": not a folder");
  root_ = fs::canonical(root_);
}

Json RecordedRuns::list() const {
  Json runs = Json::array(), evaluations = Json::array();
  std::error_code ec;
  // Not following symlinks: a link out of DIR is never listed (nor served: inside()).
  for (auto it = fs::recursive_directory_iterator(root_, fs::directory_options::skip_permission_denied, ec);
       it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (ec) break;
    if (it.depth() > 5 || !it->is_directory() || it->is_symlink()) {
      if (it->is_directory() && it.depth() > 5) it.disable_recursion_pending();
      continue;
    }
    const fs::path dir = it->path();
    const std::string rel = fs::relative(dir, root_).generic_string();
    if (fs::exists(dir / "cross_evaluation.json")) evaluations.push_back({{"path", rel}});
    if (!fs::exists(dir / "episodes.csv")) continue;
    Json entry{{"path", rel}};
    try {
      const auto run = load(dir);
      entry["episodes"] = run->episodes;
      entry["agents"] = run->agents;
    } catch (const std::exception& e) {
      entry["error"] = e.what();
    }
    runs.push_back(entry);
    it.disable_recursion_pending();  // a run's own folders (policies, checkpoints) hold no runs
  }
  auto by_path = [](const Json& a, const Json& b) { return a["path"].get<std::string>() < b["path"].get<std::string>(); };
  std::sort(runs.begin(), runs.end(), by_path);
  std::sort(evaluations.begin(), evaluations.end(), by_path);
  return {{"runs", runs}, {"evaluations", evaluations}};
}

std::shared_ptr<const RecordedRun> RecordedRuns::load(const fs::path& folder) const {
  const fs::path csv = folder / "episodes.csv";
  const auto mtime = fs::last_write_time(csv);
  const auto size = fs::file_size(csv);
  {
    std::lock_guard lock(mutex_);
    const auto it = cache_.find(folder);
    if (it != cache_.end() && it->second.mtime == mtime && it->second.size == size) return it->second.run;
  }
  auto run = std::make_shared<const RecordedRun>(
      parse_episodes_csv(read_text(csv), fs::relative(csv, root_).generic_string()));
  std::lock_guard lock(mutex_);
  cache_[folder] = {mtime, size, run};
  return run;
}

namespace {

// Rows of [from, to] in at most `max_points` buckets: [episode, td_std, td_mean, success_ratio, on].
Json decimate(const std::vector<EpisodeRow>& rows, std::int64_t from, std::int64_t to, std::size_t max_points) {
  const auto first = std::lower_bound(rows.begin(), rows.end(), from,
                                      [](const EpisodeRow& r, std::int64_t e) { return r.episode < e; });
  const auto last = std::upper_bound(rows.begin(), rows.end(), to,
                                     [](std::int64_t e, const EpisodeRow& r) { return e < r.episode; });
  const std::size_t n = static_cast<std::size_t>(last - first);
  const std::size_t bucket = std::max<std::size_t>(1, (n + max_points - 1) / std::max<std::size_t>(1, max_points));
  Json out = Json::array();
  for (auto b = first; b < last; b += static_cast<std::ptrdiff_t>(std::min<std::size_t>(bucket, last - b))) {
    const auto e = b + static_cast<std::ptrdiff_t>(std::min<std::size_t>(bucket, last - b));
    double td_std = b->td_std, td_mean = 0, success = 0;
    bool on = false;
    for (auto r = b; r < e; ++r) {
      td_std = std::max(td_std, r->td_std);
      td_mean += r->td_mean;
      success += r->success_ratio;
      on = on || r->learning_on;
    }
    const double k = static_cast<double>(e - b);
    if (k == 1) out.push_back({b->episode, b->td_std, b->td_mean, b->success_ratio, b->learning_on ? 1 : 0});
    else out.push_back({b->episode, td_std, td_mean / k, success / k, on ? 1 : 0});
  }
  return out;
}

}  // namespace

Json RecordedRuns::series(const std::string& path, std::optional<std::int64_t> from, std::optional<std::int64_t> to,
                          std::size_t max_points) const {
  const auto folder = inside(root_, path);
  if (!folder || !fs::is_regular_file(*folder / "episodes.csv"))
    throw std::invalid_argument("no run folder '" + path + "' under --runs");
  const auto run = load(*folder);
  const std::int64_t lo = from.value_or(1), hi = to.value_or(run->episodes);
  Json agents = Json::object();
  std::size_t shown = 0, total = 0;
  for (const auto& a : run->agents) {
    agents[a] = decimate(run->rows.at(a), lo, hi, max_points);
    shown += agents[a].size();
    for (const auto& r : run->rows.at(a)) total += r.episode >= lo && r.episode <= hi;
  }
  Json out{{"path", path}, {"episodes", run->episodes}, {"from", lo}, {"to", hi}, {"decimated", shown < total},
           {"columns", {"episode", "td_std", "td_mean", "success_ratio", "learning_on"}}, {"agents", agents},
           {"changes", run->changes}, {"bad_segments", bad_segments(*folder, *run)}};
  for (const char* file : {"summary.json", "config.yaml"})
    out["files"].push_back({{"name", file}, {"present", fs::exists(*folder / file)}});
  return out;
}

Json RecordedRuns::bad_segments(const fs::path& folder, const RecordedRun& run) const {
  Json out = Json::array();
  // The nearest evaluation folder above the run, within root.
  for (fs::path dir = folder.parent_path(); dir.string().size() >= root_.string().size(); dir = dir.parent_path()) {
    const fs::path file = dir / "cross_evaluation.json";
    if (fs::exists(file)) {
      Json eval;
      try {
        eval = Json::parse(read_text(file));
      } catch (const std::exception&) {
        return out;  // a broken evaluation: the run shows without its marks
      }
      const std::string rel = fs::relative(folder, dir).generic_string();
      Json me;
      for (const auto& r : eval.value("runs", Json::array()))
        if (r.is_object() && r.value("out", "") == rel) me = r;
      if (me.is_null()) return out;
      for (const auto& b : eval.value("bad_segments", Json::array())) {
        bool same = true;
        for (const char* key : {"llp", "schedule", "label", "seed"})
          same = same && b.is_object() && b.value(key, Json()) == me.value(key, Json());
        if (!same) continue;
        const std::int64_t first = b.value("episode", 1);
        std::int64_t last = run.episodes;
        for (const auto& c : run.changes)
          if (c["episode"].get<std::int64_t>() > first) {
            last = c["episode"].get<std::int64_t>() - 1;
            break;
          }
        std::string verdict;
        for (const char* what : {"collapse", "shortfall", "stuck"})
          if (b.value(what, false)) verdict += (verdict.empty() ? "" : ", ") + std::string(what);
        out.push_back({{"from", first}, {"to", last}, {"verdict", verdict}});
      }
      return out;
    }
    if (dir == root_) break;
  }
  return out;
}

Json RecordedRuns::evaluation(const std::string& path) const {
  const auto folder = inside(root_, path);
  if (!folder || !fs::is_regular_file(*folder / "cross_evaluation.json"))
    throw std::invalid_argument("no evaluation folder '" + path + "' under --runs");
  Json eval = Json::parse(read_text(*folder / "cross_evaluation.json"));
  Json rows = Json::array();
  for (const auto& r : eval.value("runs", Json::array())) {
    Json row{{"llp", r.value("llp", Json())}, {"schedule", r.value("schedule", Json())}, {"label", r.value("label", Json())},
             {"seed", r.value("seed", Json())}, {"success", r.value("success", Json())},
             {"learning_episodes", r.value("learning_episodes", Json())},
             {"breaking_changes", r.value("breaking_changes", Json())}, {"reacted", r.value("reacted", Json())}};
    const std::string out = r.value("out", "");
    if (!out.empty()) row["run"] = (fs::relative(*folder, root_) / out).lexically_normal().generic_string();
    rows.push_back(row);
  }
  return {{"path", path}, {"game", eval.value("game", Json())}, {"runs", rows},
          {"bad_segments", eval.value("bad_segments", Json::array())}};
}

}  // namespace tdswitch::monitor
