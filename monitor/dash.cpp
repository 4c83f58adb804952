#include "monitor/dash.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace tdswitch::monitor {
namespace {

// Cuts `s` to `width` display columns (each UTF-8 sequence is one column here).
std::string fit(const std::string& s, int width) {
  std::string out;
  int columns = 0;
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    const std::size_t len = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : 4;
    if (columns == width) break;
    out.append(s, i, len);
    i += len;
    ++columns;
  }
  return out;
}

std::string duration(std::int64_t ns) {
  if (ns <= 0) return "-";
  if (ns >= 1'000'000) return fmt::format("{:.1f} ms", static_cast<double>(ns) / 1e6);
  return fmt::format("{:.0f} us", static_cast<double>(ns) / 1e3);
}

}  // namespace

std::string sparkline(const std::deque<double>& values, bool unicode) {
  static const char* const kBlocks[] = {"\u2581", "\u2582", "\u2583", "\u2584", "\u2585", "\u2586", "\u2587", "\u2588"};
  static const char kAscii[] = " .:-=+*#";
  if (values.empty()) return {};
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  const double range = *hi - *lo;
  std::string out;
  for (const double v : values) {
    const int level = range > 0 ? std::clamp(static_cast<int>((v - *lo) / range * 7.0 + 0.5), 0, 7) : 3;
    if (unicode)
      out += kBlocks[level];
    else
      out += kAscii[level];
  }
  return out;
}

void DashState::on_episode_start(const Json& s) {
  const std::int64_t episode = s.value("episode", 0);
  if (episode < episode_) return;  // an older sample of the history
  episode_ = episode;
  environment_.clear();
  for (const auto& nv : s["environment"]) environment_.emplace_back(nv.value("name", ""), nv.value("value", 0.0));
  if (s.value("environment_changed", false) && (changes_.empty() || changes_.back() < episode))
    changes_.push_back(episode);
  for (const auto& l : s["learning"]) {
    const std::string name = l.value("agent", "");
    if (!agents_.contains(name)) agent_order_.push_back(name);
    agents_[name].learning_on = l.value("learning_on", false);
  }
}

void DashState::on_episode_result(const Json& s) {
  const std::string name = s.value("agent", "");
  if (!agents_.contains(name)) agent_order_.push_back(name);
  AgentView& a = agents_[name];
  const std::int64_t episode = s.value("episode", 0);
  if (a.have_result && episode <= a.result_episode) return;
  a.have_result = true;
  a.result_episode = episode;
  a.success_ratio = s.value("success_ratio", 0.0);
  a.td_mean = s.value("td_mean", 0.0);
  a.td_std = s.value("td_std", 0.0);
  a.outcome = s.value("outcome", "");
  a.recent_td_std.push_back(a.td_std);
  if (a.recent_td_std.size() > kSparkEpisodes) a.recent_td_std.pop_front();
  if (episode > episode_) episode_ = episode;  // before the next EpisodeStart arrives
}

void DashState::on_loop_stats(const Json& s, std::int64_t source_ns) {
  ProcessView& p = processes_[s.value("participant", "?")];
  const std::uint64_t iterations = s.value("iterations", std::uint64_t{0});
  if (p.have_stats && source_ns > p.last_source_ns && iterations >= p.iterations)
    p.rate_per_s = static_cast<double>(iterations - p.iterations) / (static_cast<double>(source_ns - p.last_source_ns) * 1e-9);
  p.have_stats = true;
  p.iterations = iterations;
  p.last_source_ns = source_ns;
  p.nominal_period_ns = s.value("nominal_period_ns", std::int64_t{0});
  p.lateness_p99_ns = s["lateness"].value("p99_ns", std::int64_t{0});
  p.misses = s.value("deadline_misses", std::uint64_t{0}) + s.value("missed_periods", std::uint64_t{0});
  if (p.process.empty()) p.process = s.value("process", "");
  if (p.pid.empty()) p.pid = std::to_string(s.value("pid", 0));
}

void DashState::set_process(const std::string& role, const std::string& process, const std::string& pid, bool alive) {
  ProcessView& p = processes_[role];
  if (!process.empty()) p.process = process;
  if (!pid.empty()) p.pid = pid;
  p.alive = alive;
}

std::vector<std::string> DashState::render(int width, int height, bool unicode) const {
  std::vector<std::string> lines;
  lines.push_back(fmt::format("tdswitch-monitor dash  run {}  episode {}", run_, episode_));
  std::string env = "environment:";
  for (const auto& [name, value] : environment_) env += fmt::format(" {}={:g}", name, value);
  lines.push_back(env);
  std::string changes = "last changes at episodes:";
  if (changes_.empty()) changes += " none seen";
  for (std::size_t i = changes_.size() > 6 ? changes_.size() - 6 : 0; i < changes_.size(); ++i)
    changes += fmt::format(" {}", changes_[i]);
  lines.push_back(changes);
  lines.emplace_back();
  lines.push_back(fmt::format("{:<10} {:<6} {:>6} {:>7} {:>9} {:>8}  {}", "agent", "switch", "ep", "success", "TD mean",
                              "TD std", "TD std, recent episodes"));
  for (const auto& name : agent_order_) {
    const AgentView& a = agents_.at(name);
    if (a.have_result)
      lines.push_back(fmt::format("{:<10} {:<6} {:>6} {:>7.2f} {:>+9.4f} {:>8.4f}  {}", name, a.learning_on ? "ON" : "off",
                                  a.result_episode, a.success_ratio, a.td_mean, a.td_std,
                                  sparkline(a.recent_td_std, unicode)));
    else
      lines.push_back(fmt::format("{:<10} {:<6} {:>6} {:>7} {:>9} {:>8}", name, a.learning_on ? "ON" : "off", "-", "-",
                                  "-", "-"));
  }
  lines.emplace_back();
  // 77 columns: the executable without its "tdswitch-" prefix.
  constexpr const char* kRow = "{:<19} {:<10} {:>7} {:>8} {:>7} {:>8} {:>6} {:>5}";
  lines.push_back(fmt::format(fmt::runtime(kRow), "process", "executable", "pid", "period", "rate/s", "late p99", "misses", "alive"));
  for (const auto& [role, p] : processes_) {
    const std::string period = !p.have_stats ? "-" : p.nominal_period_ns > 0 ? duration(p.nominal_period_ns) : "lockstep";
    const std::string exe = p.process.starts_with("tdswitch-") ? p.process.substr(9) : p.process;
    lines.push_back(fmt::format(fmt::runtime(kRow), role, exe, p.pid, period,
                                p.have_stats ? fmt::format("{:.1f}", p.rate_per_s) : "-", duration(p.lateness_p99_ns),
                                p.have_stats ? std::to_string(p.misses) : "-", p.alive ? "yes" : "GONE"));
  }
  if (static_cast<int>(lines.size()) > height) lines.resize(static_cast<std::size_t>(height));
  for (auto& l : lines) l = fit(l, width);
  return lines;
}

}  // namespace tdswitch::monitor
