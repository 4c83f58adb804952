#include "monitor/live_feed.hpp"

#include <fmt/format.h>

#include <map>
#include <set>

#include "monitor/run_graph.hpp"
#include "monitor/topic_tap.hpp"
#include "runtime/config.hpp"
#include "runtime/dds.hpp"
#include "runtime/qos.hpp"
#include "runtime/security.hpp"

namespace tdswitch::monitor {
namespace {

using Clock = std::chrono::steady_clock;
using runtime::TopicKind;
constexpr std::size_t kKeptBatches = 64;

double ms(const Json& ns) { return static_cast<double>(ns.get<std::int64_t>()) * 1e-6; }

// Appends the arrays of `delta` to `full`, updates the processes by role and replaces everything else
// (the format of live_feed.hpp).
void merge(Json& full, const Json& delta) {
  for (auto it = delta.begin(); it != delta.end(); ++it) {
    const std::string& key = it.key();
    if (key == "episodes" || key == "loop") {
      for (auto a = it->begin(); a != it->end(); ++a)
        for (const auto& row : *a) full[key][a.key()].push_back(row);
    } else if (key == "processes") {
      for (auto p = it->begin(); p != it->end(); ++p) full[key][p.key()] = *p;
    } else if (key == "changes" || key == "rates") {
      for (const auto& row : *it) full[key].push_back(row);
    } else {
      full[key] = *it;
    }
  }
}

// The run's endpoint pairs that share a topic and a partition but whose QoS do not match.
Json mismatches(const RunGraph& g, const std::string& run) {
  Json out = Json::array();
  const auto endpoints = g.endpoints(run);
  for (const auto& w : endpoints) {
    if (!w.writer) continue;
    for (const auto& r : endpoints) {
      if (r.writer || r.topic != w.topic || qos_compatible(w.qos, r.qos)) continue;
      out.push_back({{"topic", w.topic}, {"writer", g.role_of(w)}, {"offered", w.qos.describe()},
                     {"reader", g.role_of(r)}, {"requested", r.qos.describe()}});
    }
  }
  return out;
}

Json participants(const RunGraph& g, const std::string& run) {
  Json out = Json::array();
  for (const auto& p : g.participants(run))
    out.push_back({{"role", p.role}, {"process", p.process}, {"host", p.host}, {"pid", p.pid}, {"alive", p.alive}});
  return out;
}

// One run being read: its taps and what its samples add to the pending batch.
struct RunReader {
  runtime::Subscriber subscriber;
  std::vector<std::unique_ptr<Tap>> taps;
  std::map<std::string, std::int64_t> last_episode;  // per agent: re-sent samples count once
  std::int64_t first_stats_ns = 0;
  std::map<std::string, std::pair<std::int64_t, std::uint64_t>> last_iterations;  // role: (t, iterations)
  std::deque<std::pair<Clock::time_point, std::int64_t>> recent_results;  // for episodes/s
  std::int64_t last_start_episode = 0;
};

void on_result(RunReader& r, const Json& s, Json& pending) {
  const std::string agent = s["agent"].get<std::string>();
  const std::int64_t episode = s["episode"].get<std::int64_t>();
  auto [last, fresh] = r.last_episode.try_emplace(agent, 0);
  if (episode <= last->second) return;
  last->second = episode;
  pending["episodes"][agent].push_back(
      {episode, s["td_std"], s["td_mean"], s["success_ratio"], s["learning_on"].get<bool>() ? 1 : 0});
  r.recent_results.emplace_back(Clock::now(), episode);
}

void on_start(RunReader& r, const Json& s, Json& pending) {
  const std::int64_t episode = s["episode"].get<std::int64_t>();
  if (episode <= r.last_start_episode) return;
  const bool first = r.last_start_episode == 0;
  r.last_start_episode = episode;
  if (!first && !s["environment_changed"].get<bool>()) return;
  Json environment = Json::object();
  for (const auto& nv : s["environment"]) environment[nv["name"].get<std::string>()] = nv["value"];
  pending["changes"].push_back({{"episode", episode}, {"environment", environment}, {"joined", first}});
}

void on_stats(RunReader& r, const TapSample& sample, Json& pending) {
  const Json& s = sample.fields;
  const std::string role = s["participant"].get<std::string>();
  if (r.first_stats_ns == 0) r.first_stats_ns = sample.source_ns;
  const double t = static_cast<double>(sample.source_ns - r.first_stats_ns) * 1e-9;
  const auto misses = s["missed_periods"].get<std::uint64_t>() + s["deadline_misses"].get<std::uint64_t>();
  const auto iterations = s["iterations"].get<std::uint64_t>();
  const std::int64_t nominal = s["nominal_period_ns"].get<std::int64_t>();
  double rate = 0;
  if (const auto it = r.last_iterations.find(role); it != r.last_iterations.end() && sample.source_ns > it->second.first)
    rate = static_cast<double>(iterations - it->second.second) / (static_cast<double>(sample.source_ns - it->second.first) * 1e-9);
  r.last_iterations[role] = {sample.source_ns, iterations};
  pending["processes"][role] = {{"process", s["process"]}, {"pid", s["pid"]}, {"nominal_period_ms", ms(s["nominal_period_ns"])},
                                {"iterations", iterations}, {"rate_per_s", rate}, {"misses", misses},
                                {"lateness_p99_ms", ms(s["lateness"]["p99_ns"])}, {"dropped", s["dropped"]}};
  if (nominal > 0)
    pending["loop"][role].push_back({t, ms(s["period"]["median_ns"]), ms(s["period"]["p99_ns"]), ms(s["lateness"]["median_ns"]),
                                     ms(s["lateness"]["p99_ns"]), misses});
  if (nominal == 0 && role == "plant" && rate > 0) {
    while (!r.recent_results.empty() && Clock::now() - r.recent_results.front().first > std::chrono::seconds(5))
      r.recent_results.pop_front();
    double episodes_per_s = 0;
    if (r.recent_results.size() >= 2) {
      const double span = std::chrono::duration<double>(r.recent_results.back().first - r.recent_results.front().first).count();
      if (span > 0) episodes_per_s = static_cast<double>(r.recent_results.back().second - r.recent_results.front().second) / span;
    }
    pending["rates"].push_back({t, episodes_per_s, rate});
  }
}

}  // namespace

struct LiveFeed::State {
  Json full = Json::object();  // "runs": {...}
};

LiveFeed::LiveFeed(const CommonOptions& common) : state_(std::make_unique<State>()) {
  state_->full["runs"] = Json::object();
  thread_ = std::thread([this, common] {
    try {
      run(common);
    } catch (const std::exception& e) {
      std::lock_guard lock(mutex_);
      error_ = e.what();
      std::fprintf(stderr, "tdswitch-monitor: serve: the live feed stopped: %s\n", e.what());
    }
    std::lock_guard lock(mutex_);
    stopping_ = true;
    batch_ready_.notify_all();
  });
}

LiveFeed::~LiveFeed() {
  stop();
  if (thread_.joinable()) thread_.join();
}

void LiveFeed::stop() {
  std::lock_guard lock(mutex_);
  stopping_ = true;
  batch_ready_.notify_all();
}

bool LiveFeed::stopped() const {
  std::lock_guard lock(mutex_);
  return stopping_;
}

std::pair<std::uint64_t, std::string> LiveFeed::snapshot() const {
  std::lock_guard lock(mutex_);
  Json s = state_->full;
  s["seq"] = seq_;
  if (!error_.empty()) s["error"] = error_;
  return {seq_, s.dump()};
}

bool LiveFeed::batches_after(std::uint64_t seq, std::chrono::milliseconds wait,
                             std::vector<std::pair<std::uint64_t, std::string>>& out) const {
  std::unique_lock lock(mutex_);
  batch_ready_.wait_for(lock, wait, [&] { return stopping_ || seq_ > seq; });
  if (stopping_) return false;
  if (seq_ > seq && (batches_.empty() || batches_.front().first > seq + 1)) return false;
  for (const auto& b : batches_)
    if (b.first > seq) out.push_back(b);
  return true;
}

void LiveFeed::publish(Json& batch) {
  // Merged and numbered under one lock: a snapshot holds either all of a batch or none of it.
  std::lock_guard lock(mutex_);
  for (auto it = batch["runs"].begin(); it != batch["runs"].end(); ++it) merge(state_->full["runs"][it.key()], *it);
  ++seq_;
  batch["seq"] = seq_;
  batches_.emplace_back(seq_, batch.dump());
  if (batches_.size() > kKeptBatches) batches_.pop_front();
  batch_ready_.notify_all();
}

void LiveFeed::run(const CommonOptions& common) {
  runtime::ParticipantOptions po;
  po.domain = common.domain;
  po.config = runtime::resolve_domain_config(common.dds_config);
  if (!common.secure.empty()) po.config = runtime::with_security(std::move(*po.config), common.secure, "monitor");
  runtime::Participant participant(po);
  RunGraph graph(participant);
  runtime::WaitSet waitset(participant);
  dds_attach_t token = 1;
  for (const dds_entity_t c : graph.conditions()) waitset.attach(c, token++);
  const std::string stats_topic(runtime::topic_name(TopicKind::kLoopStats));
  std::map<std::string, std::unique_ptr<RunReader>> readers;
  std::set<std::string> known;
  std::map<std::string, std::string> last_graph;  // per run: participants and mismatches as sent
  Json pending = Json::object();
  auto next_batch = Clock::now() + kBatchPeriod;
  while (!stopped()) {
    waitset.wait(std::chrono::milliseconds(50));
    graph.update();
    for (const auto& run : graph.runs()) {
      if (!common.run.empty() && run != common.run) continue;
      known.insert(run);
      // As `dash`: readers only once the plant's start-up matching is over (its LoopStats writer).
      if (readers.count(run) || !graph.has_writer(run, "plant", stats_topic) || !graph.alive(run, "plant")) continue;
      auto r = std::make_unique<RunReader>(RunReader{runtime::Subscriber(participant, runtime::watch_all_partitions_qos(run)), {}, {}, 0, {}, {}, 0});
      for (const TopicKind k : {TopicKind::kEpisodeStart, TopicKind::kEpisodeResult, TopicKind::kLoopStats}) {
        r->taps.push_back(make_tap(participant, r->subscriber, k));
        waitset.attach(r->taps.back()->read_condition(), token++);
      }
      readers.emplace(run, std::move(r));
    }
    for (auto& [run, r] : readers) {
      Json& p = pending["runs"][run];
      for (auto& tap : r->taps)
        tap->take([&](const TapSample& s) {
          if (tap->kind() == TopicKind::kEpisodeResult) on_result(*r, s.fields, p);
          if (tap->kind() == TopicKind::kEpisodeStart) on_start(*r, s.fields, p);
          if (tap->kind() == TopicKind::kLoopStats) on_stats(*r, s, p);
        });
      if (p.empty()) pending["runs"].erase(run);
    }
    if (Clock::now() < next_batch) continue;
    next_batch = Clock::now() + kBatchPeriod;
    for (const auto& run : known) {
      const bool ended = graph.seen(run, "plant") ? !graph.alive(run, "plant") : !graph.alive(run, "launcher");
      Json g{{"participants", participants(graph, run)}, {"mismatches", mismatches(graph, run)}, {"ended", ended}};
      std::string text = g.dump();
      if (last_graph[run] != text) {
        last_graph[run] = std::move(text);
        pending["runs"][run].update(g);
      }
      if (ended && readers.count(run)) {
        for (auto& tap : readers[run]->taps) waitset.detach(tap->read_condition());
        readers.erase(run);  // what it had is sent; the run's writers are gone
      }
    }
    if (pending.empty() || pending["runs"].empty()) continue;
    publish(pending);
    pending = Json::object();
  }
}

}  // namespace tdswitch::monitor
