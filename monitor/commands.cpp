#include "monitor/commands.hpp"

#include <fmt/format.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>

#include "monitor/dash.hpp"
#include "monitor/rate.hpp"
#include "monitor/run_graph.hpp"
#include "monitor/topic_tap.hpp"
#include "runtime/config.hpp"
#include "runtime/dds.hpp"
#include "runtime/qos.hpp"
#include "runtime/security.hpp"

namespace tdswitch::monitor {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using runtime::TopicKind;

constexpr const char* kTool = "tdswitch-monitor";
constexpr auto kSlice = 200ms;    // the longest a watch loop sleeps: run-end checks, key presses
constexpr auto kSettle = 500ms;   // discovery of a run's other participants after the first

int fail(const std::string& message, int code) {
  std::fprintf(stderr, "%s: error: %s\n", kTool, message.c_str());
  return code;
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

// A monitor's connection to the domain: an anonymous participant (no identity: discovery barriers
// never count it), the discovery view and one waitset for everything it reads.
class Session final {
 public:
  explicit Session(const CommonOptions& o)
      : options_(o), signals_(o.stop), participant_(participant_options(o)), graph_(participant_), waitset_(participant_) {
    dds_attach_t token = 1;
    for (const dds_entity_t c : graph_.conditions()) waitset_.attach(c, token++);
    signals_.notify(waitset_);
  }

  RunGraph& graph() { return graph_; }
  const runtime::Participant& participant() const { return participant_; }
  runtime::WaitSet& waitset() { return waitset_; }
  const CommonOptions& options() const { return options_; }

  // Waits up to `wait` for something to arrive; false once shutdown (Ctrl-C) was requested.
  bool wait(std::chrono::nanoseconds wait) {
    const auto r = waitset_.wait(wait);
    graph_.update();
    return !r.shutdown;
  }

  // The run to watch: --run, or the one run visible. Empty after printing why (exit 1).
  std::string choose_run() {
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(options_.timeout_s));
    std::optional<Clock::time_point> first_seen;
    for (;;) {
      graph_.update();
      const auto runs = graph_.runs();
      if (!options_.run.empty()) {
        if (std::find(runs.begin(), runs.end(), options_.run) != runs.end()) return options_.run;
      } else if (!runs.empty()) {
        if (!first_seen) first_seen = Clock::now();
        if (Clock::now() - *first_seen >= kSettle) {
          if (runs.size() == 1) return runs.front();
          fail("several runs are visible in domain " + std::to_string(options_.domain) + " (" + join(runs) +
                   "): choose one with --run",
               1);
          return {};
        }
      }
      if (Clock::now() >= deadline) {
        if (!options_.run.empty())
          fail(fmt::format("run '{}' is not visible in domain {} after {:.1f} s (visible: {})", options_.run,
                           options_.domain, options_.timeout_s, runs.empty() ? "none" : join(runs)),
               1);
        else
          fail(fmt::format("no tdswitch run visible in domain {} after {:.1f} s", options_.domain, options_.timeout_s), 1);
        return {};
      }
      if (!wait(std::min<std::chrono::nanoseconds>(kSlice, deadline - Clock::now()))) return {};
    }
  }

  // The run is over once its plant left (a clean exit is seen at once, a killed one when its lease
  // expires), or, for a run without a plant, once none of its participants is left.
  bool ended(const std::string& run) const {
    if (graph_.seen(run, "plant")) return !graph_.alive(run, "plant");
    const auto runs = graph_.runs();
    return std::find(runs.begin(), runs.end(), run) == runs.end();
  }

  // Data readers wait until the plant's LoopStats writer exists: the plant creates it once its
  // start-up matching (PlantLink::wait_matched) is over, so the monitor's readers are never counted
  // there as a controller's or switch's. False if the run ended or Ctrl-C first.
  bool wait_until_started(const std::string& run) {
    const std::string stats_topic(runtime::topic_name(TopicKind::kLoopStats));
    bool said = false;
    const auto since = Clock::now();
    while (!graph_.has_writer(run, "plant", stats_topic)) {
      if (ended(run)) return false;
      // Not at once: a running plant's endpoints are discovered a moment after the plant itself.
      if (!said && Clock::now() - since > 2s) {
        std::fprintf(stderr, "%s: run %s is starting; waiting for its plant\n", kTool, run.c_str());
        said = true;
      }
      if (!wait(kSlice)) return false;
    }
    return true;
  }

 private:
  static runtime::ParticipantOptions participant_options(const CommonOptions& o) {
    runtime::ParticipantOptions p;
    p.domain = o.domain;
    p.config = runtime::resolve_domain_config(o.dds_config);
    if (!o.secure.empty()) p.config = runtime::with_security(std::move(*p.config), o.secure, "monitor");
    return p;
  }

  CommonOptions options_;
  runtime::ShutdownOnSignal signals_;
  runtime::Participant participant_;
  RunGraph graph_;
  runtime::WaitSet waitset_;
};

// Readers of some topics of one run, attached to the session's waitset.
class Taps final {
 public:
  Taps(Session& session, const std::string& run, const std::vector<TopicKind>& kinds)
      : subscriber_(session.participant(), runtime::watch_all_partitions_qos(run)) {
    dds_attach_t token = 100;
    for (const TopicKind k : kinds) {
      taps_.push_back(make_tap(session.participant(), subscriber_, k));
      session.waitset().attach(taps_.back()->read_condition(), token++);
    }
  }
  // Every tap's samples, tap by tap.
  void take(const std::function<void(TopicKind, const TapSample&)>& on_sample) {
    for (auto& t : taps_) t->take([&](const TapSample& s) { on_sample(t->kind(), s); });
  }

 private:
  runtime::Subscriber subscriber_;
  std::vector<std::unique_ptr<Tap>> taps_;
};

TopicKind topic_or_throw(const std::string& name) {
  if (auto kind = find_topic(name)) return *kind;
  throw std::invalid_argument("unknown topic '" + name + "' (known: " + known_topics() + ")");
}

// How a watch ended; finish() says so and gives the exit code.
enum class WatchEnd { kDone, kInterrupted, kRunEnded, kNoRun };

int finish(WatchEnd end, const std::string& run) {
  if (end == WatchEnd::kRunEnded) std::fprintf(stderr, "%s: run %s ended (its plant left)\n", kTool, run.c_str());
  return end == WatchEnd::kNoRun ? 1 : 0;
}

// Watches `kinds` of the chosen run (its id into `run`), calling on_sample for each sample until it
// returns false, the run ends, or Ctrl-C; on_idle(session, run) after each wake-up.
template <class OnSample, class OnIdle>
WatchEnd watch(const CommonOptions& common, const std::vector<TopicKind>& kinds, std::string& run, OnSample&& on_sample,
               OnIdle&& on_idle) {
  Session session(common);
  run = session.choose_run();
  if (run.empty()) return session.waitset().shutdown_requested() ? WatchEnd::kInterrupted : WatchEnd::kNoRun;
  if (!session.wait_until_started(run))
    return session.waitset().shutdown_requested() ? WatchEnd::kInterrupted : WatchEnd::kRunEnded;
  Taps taps(session, run, kinds);
  bool more = true;
  auto take = [&] {
    taps.take([&](TopicKind k, const TapSample& s) {
      if (more) more = on_sample(k, s);
    });
  };
  for (;;) {
    const bool alive = session.wait(kSlice);
    take();
    if (!more) return WatchEnd::kDone;
    on_idle(session, run);
    if (!alive) return WatchEnd::kInterrupted;
    if (session.ended(run)) {
      take();  // what arrived just before
      return more ? WatchEnd::kRunEnded : WatchEnd::kDone;
    }
  }
}

// ---- text forms ---------------------------------------------------------------------------------

std::string scalar_text(const Json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) return fmt::format("{:.6g}", v.get<double>());
  return v.dump();
}

// Arrays of numbers "[1 2 3]", of name/value pairs "mass=1 friction=0.1"; nested objects a.b=.
std::string value_text(const Json& v) {
  if (v.is_array()) {
    std::string out;
    for (const auto& e : v) {
      if (!out.empty()) out += ' ';
      if (e.is_object() && e.size() == 2) {
        auto it = e.begin();
        out += scalar_text(*it) + "=" + scalar_text(*std::next(it));
      } else {
        out += scalar_text(e);
      }
    }
    return "[" + out + "]";
  }
  if (v.is_object()) {
    std::string out;
    for (auto it = v.begin(); it != v.end(); ++it) out += (out.empty() ? "" : " ") + it.key() + "=" + scalar_text(*it);
    return "{" + out + "}";
  }
  return scalar_text(v);
}

std::string sample_text(TopicKind kind, const TapSample& s) {
  std::string out(short_name(kind));
  for (auto it = s.fields.begin(); it != s.fields.end(); ++it) out += " " + it.key() + "=" + value_text(*it);
  return out;
}

// CSV: objects flattened to dotted columns, arrays joined by spaces.
void flatten(const Json& v, const std::string& prefix, std::vector<std::pair<std::string, std::string>>& out) {
  if (v.is_object()) {
    for (auto it = v.begin(); it != v.end(); ++it) flatten(*it, prefix.empty() ? it.key() : prefix + "." + it.key(), out);
    return;
  }
  std::string text = value_text(v);
  if (v.is_array()) text = text.substr(1, text.size() - 2);
  out.emplace_back(prefix, text);
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// ---- the terminal for dash ------------------------------------------------------------------------

// Keys without Enter and no echo while dash runs; Ctrl-C still raises SIGINT (ISIG kept).
class RawKeys final {
 public:
  RawKeys() {
    if (!::isatty(0) || ::tcgetattr(0, &saved_) != 0) return;
    termios raw = saved_;
    raw.c_lflag &= static_cast<tcflag_t>(~(ICANON | ECHO));
    raw.c_cc[VMIN] = 0;
    raw.c_cc[VTIME] = 0;
    active_ = ::tcsetattr(0, TCSANOW, &raw) == 0;
  }
  ~RawKeys() {
    if (active_) ::tcsetattr(0, TCSANOW, &saved_);
  }
  RawKeys(const RawKeys&) = delete;
  RawKeys& operator=(const RawKeys&) = delete;
  bool quit_pressed() const {
    if (!active_) return false;
    pollfd p{0, POLLIN, 0};
    while (::poll(&p, 1, 0) > 0 && (p.revents & POLLIN)) {
      char c = 0;
      if (::read(0, &c, 1) != 1) return false;
      if (c == 'q' || c == 'Q') return true;
    }
    return false;
  }

 private:
  termios saved_{};
  bool active_ = false;
};

// The alternate screen without a cursor while dash runs, restored on every exit path.
class FullScreen final {
 public:
  FullScreen() { std::fputs("\x1b[?1049h\x1b[?25l", stdout); }
  ~FullScreen() {
    std::fputs("\x1b[?25h\x1b[?1049l", stdout);
    std::fflush(stdout);
  }
  FullScreen(const FullScreen&) = delete;
  FullScreen& operator=(const FullScreen&) = delete;
  void draw(const std::vector<std::string>& lines) {
    std::string frame = "\x1b[H";
    for (const auto& l : lines) frame += l + "\x1b[K\r\n";
    frame += "\x1b[J";
    std::fputs(frame.c_str(), stdout);
    std::fflush(stdout);
  }
};

bool utf8_locale() {
  for (const char* var : {"LC_ALL", "LC_CTYPE", "LANG"}) {
    const char* v = std::getenv(var);
    if (v != nullptr && *v != '\0') {
      const std::string s(v);
      return s.find("UTF-8") != std::string::npos || s.find("utf8") != std::string::npos ||
             s.find("utf-8") != std::string::npos;
    }
  }
  return false;
}

}  // namespace

// ---- list -------------------------------------------------------------------------------------------

int list_command(const CommonOptions& common) {
  Session session(common);
  const auto deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(common.timeout_s));
  // Until a run is visible, then until discovery has been quiet for a moment (endpoints arrive after
  // their participants), at most 3 s more.
  auto visible = [&] {
    const auto runs = session.graph().runs();
    return common.run.empty() ? !runs.empty() : std::find(runs.begin(), runs.end(), common.run) != runs.end();
  };
  while (!visible()) {
    if (Clock::now() >= deadline)
      return fail(common.run.empty()
                      ? fmt::format("no tdswitch run visible in domain {} after {:.1f} s", common.domain, common.timeout_s)
                      : fmt::format("run '{}' is not visible in domain {} after {:.1f} s", common.run, common.domain,
                                    common.timeout_s),
                  1);
    if (!session.wait(kSlice)) return 0;
  }
  const auto settle_until = Clock::now() + 3s;
  auto quiet_since = Clock::now();
  while (Clock::now() < settle_until && Clock::now() - quiet_since < kSettle) {
    if (session.graph().update()) quiet_since = Clock::now();
    if (!session.wait(100ms)) return 0;
    if (session.graph().update()) quiet_since = Clock::now();
  }

  RunGraph& g = session.graph();
  std::vector<std::string> runs = g.runs();
  if (!common.run.empty()) runs = {common.run};
  for (const auto& run : runs) {
    const auto participants = g.participants(run);
    std::size_t alive = 0;
    for (const auto& p : participants) alive += p.alive ? 1 : 0;
    fmt::print("run {} (domain {}, partition {})\n", run, common.domain, runtime::partition_name(run));
    fmt::print("  participants ({}):\n", alive);
    for (const auto& p : participants) {
      if (!p.alive) continue;
      fmt::print("    {:<18} {:<20} pid {:<8} host {}\n", p.role, p.process.empty() ? "?" : p.process,
                 p.pid.empty() ? "?" : p.pid, p.host.empty() ? "?" : p.host);
    }
    const auto endpoints = g.endpoints(run);
    std::map<std::string, std::vector<const EndpointInfo*>> by_topic;
    for (const auto& e : endpoints) by_topic[e.topic].push_back(&e);
    fmt::print("  topics ({}):\n", by_topic.size());
    for (const auto& [topic, list] : by_topic) {
      // The topic's QoS as its writers offer it (its readers' when it has none).
      const EndpointInfo* first = list.front();
      fmt::print("    {}  type {}  {}\n", topic, first->type, first->qos.describe());
      for (const EndpointInfo* e : list) {
        std::vector<std::string> peers;
        for (const auto& m : g.matched(run, *e)) peers.push_back(g.role_of(m));
        std::sort(peers.begin(), peers.end());
        const std::string qos = e->qos.describe() == first->qos.describe() ? "" : "  [" + e->qos.describe() + "]";
        fmt::print("      {} {:<18} {} {}{}\n", e->writer ? "writer" : "reader", g.role_of(*e), e->writer ? "->" : "<-",
                   peers.empty() ? "(not matched)" : join(peers), qos);
      }
    }
  }
  std::fflush(stdout);
  return 0;
}

// ---- echo -------------------------------------------------------------------------------------------

int echo_command(const CommonOptions& common, const EchoOptions& options) {
  TopicKind kind;
  try {
    kind = topic_or_throw(options.topic);
  } catch (const std::invalid_argument& e) {
    return fail(e.what(), 2);
  }
  std::size_t printed = 0;
  std::string run;
  const WatchEnd end = watch(
      common, {kind}, run,
      [&](TopicKind k, const TapSample& s) {
        if (!options.agent.empty() && s.key != options.agent) return true;
        if (options.json) {
          Json line = {{"topic", std::string(short_name(k))}, {"source_time", static_cast<double>(s.source_ns) * 1e-9}};
          line.update(s.fields);
          std::fputs((line.dump() + "\n").c_str(), stdout);
        } else {
          std::fputs((sample_text(k, s) + "\n").c_str(), stdout);
        }
        std::fflush(stdout);
        ++printed;
        return options.count == 0 || printed < options.count;
      },
      [](Session&, const std::string&) {});
  return finish(end, run);
}

// ---- hz ---------------------------------------------------------------------------------------------

int hz_command(const CommonOptions& common, const HzOptions& options) {
  TopicKind kind;
  try {
    kind = topic_or_throw(options.topic);
    if (options.window == 0) throw std::invalid_argument("--window: must be at least 1");
  } catch (const std::invalid_argument& e) {
    return fail(e.what(), 2);
  }
  RateWindow window(options.window);
  // One event per distinct (episode, step) of the chosen instances (per episode for per-episode
  // topics): the plant's tick, whatever the number of agents; re-sent samples do not count twice.
  std::map<std::string, std::pair<std::int64_t, std::int64_t>> last_of_key;
  std::pair<std::int64_t, std::int64_t> last_event{-1, -1};
  auto next_print = Clock::now() + 1s;
  bool any = false;
  std::string run;
  const WatchEnd end = watch(
      common, {kind}, run,
      [&](TopicKind, const TapSample& s) {
        if (!options.agent.empty() && s.key != options.agent) return true;
        const std::pair<std::int64_t, std::int64_t> at{s.episode, s.step};
        if (s.episode >= 0) {
          if (options.agent.empty()) {
            if (at <= last_event) return true;
            last_event = at;
          } else {
            auto& last = last_of_key[s.key];
            if (any && at <= last) return true;
            last = at;
          }
        }
        any = true;
        window.add(s.source_ns);
        return true;
      },
      [&](Session&, const std::string&) {
        if (Clock::now() < next_print) return;
        next_print += 1s;
        if (Clock::now() > next_print) next_print = Clock::now() + 1s;
        const RateStats r = window.stats();
        if (r.periods == 0) {
          fmt::print("no new samples\n");
        } else {
          fmt::print("average rate: {:.3f} Hz\tmin: {:.6f} s  max: {:.6f} s  std dev: {:.6f} s  window: {}\n", r.rate_hz,
                     r.min_s, r.max_s, r.std_s, r.periods);
        }
        std::fflush(stdout);
      });
  return finish(end, run);
}

// ---- record -----------------------------------------------------------------------------------------

int record_command(const CommonOptions& common, const RecordOptions& options) {
  std::vector<TopicKind> kinds;
  try {
    for (const auto& t : options.topics) kinds.push_back(topic_or_throw(t));
  } catch (const std::invalid_argument& e) {
    return fail(e.what(), 2);
  }
  // Columns: the union of the topics' fields, in the order they first appear.
  std::vector<std::string> columns{"topic", "source_time"};
  for (const TopicKind k : kinds) {
    std::vector<std::pair<std::string, std::string>> fields;
    flatten(prototype(k), "", fields);
    for (const auto& [name, value] : fields)
      if (std::find(columns.begin(), columns.end(), name) == columns.end()) columns.push_back(name);
  }
  std::ofstream csv(options.out);
  if (!csv) return fail("cannot write '" + options.out + "'", 2);
  for (std::size_t i = 0; i < columns.size(); ++i) csv << (i ? "," : "") << csv_field(columns[i]);
  csv << '\n' << std::flush;
  std::size_t rows = 0;
  std::string run;
  const WatchEnd end = watch(
      common, kinds, run,
      [&](TopicKind k, const TapSample& s) {
        std::vector<std::pair<std::string, std::string>> fields;
        flatten(s.fields, "", fields);
        std::map<std::string, std::string> by_name(fields.begin(), fields.end());
        by_name["topic"] = std::string(short_name(k));
        by_name["source_time"] = fmt::format("{:.9f}", static_cast<double>(s.source_ns) * 1e-9);
        for (std::size_t i = 0; i < columns.size(); ++i) csv << (i ? "," : "") << csv_field(by_name[columns[i]]);
        csv << '\n';
        ++rows;
        return options.count == 0 || rows < options.count;
      },
      [&](Session&, const std::string&) { csv.flush(); });
  csv.flush();
  const int rc = finish(end, run);
  if (end != WatchEnd::kNoRun) std::fprintf(stderr, "%s: %zu samples written to %s\n", kTool, rows, options.out.c_str());
  return rc;
}

// ---- dash -------------------------------------------------------------------------------------------

int dash_command(const CommonOptions& common) {
  const bool tty = ::isatty(1) != 0;
  const bool unicode = utf8_locale();
  std::optional<DashState> state;
  std::unique_ptr<FullScreen> screen;
  std::unique_ptr<RawKeys> keys;
  auto next_frame = Clock::now();
  auto next_plain = Clock::now();
  std::vector<std::string> last_plain;
  std::string run_id;
  const WatchEnd end = watch(
      common, {TopicKind::kEpisodeStart, TopicKind::kEpisodeResult, TopicKind::kLoopStats}, run_id,
      [&](TopicKind k, const TapSample& s) {
        if (!state) state.emplace(run_id);  // watch() set the run before the first sample
        if (k == TopicKind::kEpisodeStart) state->on_episode_start(s.fields);
        if (k == TopicKind::kEpisodeResult) state->on_episode_result(s.fields);
        if (k == TopicKind::kLoopStats) state->on_loop_stats(s.fields, s.source_ns);
        return true;
      },
      [&](Session& session, const std::string& run) {
        if (!state) state.emplace(run);
        if (tty && !screen) {
          {
            screen = std::make_unique<FullScreen>();
            keys = std::make_unique<RawKeys>();
          }
        }
        for (const auto& p : session.graph().participants(run)) state->set_process(p.role, p.process, p.pid, p.alive);
        if (keys && keys->quit_pressed()) session.waitset().request_shutdown();
        const auto now = Clock::now();
        if (screen) {
          if (now < next_frame) return;
          next_frame = now + 250ms;
          winsize ws{};
          int width = 80, height = 24;
          if (::ioctl(1, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0 && ws.ws_row > 0) {
            width = ws.ws_col;
            height = ws.ws_row;
          }
          auto lines = state->render(width, height - 1, unicode);
          lines.push_back(std::string("q or Ctrl-C quits").substr(0, static_cast<std::size_t>(width)));
          screen->draw(lines);
        } else {
          // Not a terminal: the frame as plain lines, when it changed, at most once a second.
          if (now < next_plain || !state->has_data()) return;
          auto lines = state->render(80, 1000, unicode);
          if (lines == last_plain) return;
          next_plain = now + 1s;
          last_plain = lines;
          for (const auto& l : lines) std::fputs((l + "\n").c_str(), stdout);
          std::fputs("\n", stdout);
          std::fflush(stdout);
        }
      });
  keys.reset();
  screen.reset();  // leave the alternate screen before any message
  return finish(end, run_id);
}

}  // namespace tdswitch::monitor
