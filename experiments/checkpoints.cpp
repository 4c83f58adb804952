#include "experiments/checkpoints.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <utility>
#include <fmt/format.h>

namespace tdswitch::experiments {

namespace fs = std::filesystem;

namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::optional<int> episode_of(const fs::path& file) {
  const std::string name = file.filename().string();
  if (name.size() != 16 || name.rfind("ep-", 0) != 0 || name.substr(11) != ".ckpt") return std::nullopt;
  const std::string digits = name.substr(3, 8);
  if (!std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) return std::nullopt;
  return std::stoi(digits);
}

std::vector<int> episodes_in(const fs::path& dir) {
  std::vector<int> list;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec))
    if (const auto e = episode_of(entry.path())) list.push_back(*e);
  std::sort(list.begin(), list.end());
  return list;
}

}  // namespace

fs::path CheckpointStore::role_dir(const fs::path& out, const std::string& role) {
  std::string name = role;
  std::replace(name.begin(), name.end(), '/', '-');
  return out / "checkpoints" / name;
}

CheckpointStore::CheckpointStore(const fs::path& out, CheckpointIdentity identity)
    : dir_(role_dir(out, identity.role)), identity_(std::move(identity)) {}

fs::path CheckpointStore::path_of(int episode) const { return dir_ / fmt::format("ep-{:08d}.ckpt", episode); }

void CheckpointStore::save(int episode, facl::Checkpoint c, bool durable) const {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw facl::CheckpointError(fmt::format("cannot create '{}': {}", dir_.string(), ec.message()));
  facl::StateWriter header;
  header.put_string(identity_.experiment);
  header.put_string(identity_.config_hash);
  header.put_string(identity_.role);
  header.put(static_cast<std::int32_t>(episode));
  c.sections.insert(c.sections.begin(), {"header", header.bytes()});
  facl::write_checkpoint(path_of(episode), c, durable);
  const auto list = episodes_in(dir_);
  for (size_t i = 0; i + kKeptCheckpoints < list.size(); ++i) fs::remove(path_of(list[i]), ec);
}

CheckpointStore::~CheckpointStore() {
  if (writer_.joinable()) writer_.join();
}

void CheckpointStore::save_async(int episode, facl::Checkpoint c) {
  wait();
  writer_ = std::thread([this, episode, c = std::move(c)]() mutable {
    try {
      save(episode, std::move(c));
    } catch (...) {
      error_ = std::current_exception();
    }
  });
}

void CheckpointStore::wait() {
  if (writer_.joinable()) writer_.join();
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

std::vector<int> CheckpointStore::episodes() const { return episodes_in(dir_); }

facl::Checkpoint CheckpointStore::load(int episode) const {
  const fs::path path = path_of(episode);
  facl::Checkpoint c = facl::read_checkpoint(path);
  const std::string source = path.string();
  facl::StateReader header(c.section("header", source), source + " (header)");
  const std::string experiment = header.get_string();
  const std::string hash = header.get_string();
  const std::string role = header.get_string();
  const int at = header.get<std::int32_t>();
  header.expect_end();
  if (experiment != identity_.experiment)
    header.fail(fmt::format("is of the experiment '{}', this run is '{}'", experiment, identity_.experiment));
  if (hash != identity_.config_hash)
    header.fail(fmt::format("was saved with another configuration (config hash {}, this run's is {})", hash,
                            identity_.config_hash));
  if (role != identity_.role) header.fail(fmt::format("belongs to '{}', not '{}'", role, identity_.role));
  if (at != episode) header.fail(fmt::format("holds episode {}, its name says {}", at, episode));
  return c;
}

std::optional<std::pair<int, facl::Checkpoint>> CheckpointStore::load_latest() const {
  const auto list = episodes();
  if (list.empty()) return std::nullopt;
  std::string errors;
  for (auto it = list.rbegin(); it != list.rend(); ++it) {
    try {
      return std::pair{*it, load(*it)};
    } catch (const facl::CheckpointError& e) {
      std::fprintf(stderr, "skipping a checkpoint that does not load: %s\n", e.what());
      errors += (errors.empty() ? "" : "; ") + std::string(e.what());
    }
  }
  throw facl::CheckpointError("no checkpoint in " + dir_.string() + " loads: " + errors);
}

std::optional<int> latest_common_checkpoint(const fs::path& out, const std::vector<std::string>& roles) {
  std::optional<std::vector<int>> common;
  for (const auto& role : roles) {
    const fs::path dir = CheckpointStore::role_dir(out, role);
    std::vector<int> mine;
    for (const int e : episodes_in(dir)) {
      try {
        (void)facl::read_checkpoint(dir / fmt::format("ep-{:08d}.ckpt", e));
        mine.push_back(e);
      } catch (const facl::CheckpointError& error) {
        std::fprintf(stderr, "skipping a checkpoint that does not read back: %s\n", error.what());
      }
    }
    if (!common) {
      common = mine;
      continue;
    }
    std::vector<int> both;
    std::set_intersection(common->begin(), common->end(), mine.begin(), mine.end(), std::back_inserter(both));
    common = std::move(both);
  }
  if (!common || common->empty()) return std::nullopt;
  return common->back();
}

CheckpointClock::CheckpointClock(CheckpointCadence cadence) : cadence_(cadence), last_(now_s()) {}

bool CheckpointClock::due(int episode) {
  if (cadence_.every_episodes > 0) return episode % cadence_.every_episodes == 0;
  return now_s() - last_ >= cadence_.every_seconds;
}

void CheckpointClock::saved() { last_ = now_s(); }

NodeCheckpoints::NodeCheckpoints(const fs::path& out, CheckpointIdentity identity, int every, int episodes)
    : store_(out, std::move(identity)), every_(every), episodes_(episodes) {}

std::string NodeCheckpoints::load(int episode) const {
  const facl::Checkpoint c = store_.load(episode);
  return c.section("state", (store_.dir() / fmt::format("ep-{:08d}.ckpt", episode)).string());
}

void NodeCheckpoints::write(int episode, const std::string& state) {
  facl::Checkpoint c;
  c.add("state", state);
  store_.save_async(episode, std::move(c));
  saved_ = episode;
}

void NodeCheckpoints::episode_done(int episode, std::string state) {
  std::lock_guard lock(mutex_);
  last_ = episode;
  state_ = std::move(state);
  if (episode == 0 || episode % every_ == 0 || episode == episodes_) write(episode, state_);
}

void NodeCheckpoints::save_last() noexcept {
  std::lock_guard lock(mutex_);
  if (last_ < 0 || last_ == saved_) return;
  try {
    store_.wait();
    facl::Checkpoint c;
    c.add("state", state_);
    store_.save(last_, std::move(c), false);
    saved_ = last_;
    std::fprintf(stderr, "saved the checkpoint of episode %d in %s\n", last_, store_.dir().c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "could not save the checkpoint of episode %d: %s\n", last_, e.what());
  }
}

}  // namespace tdswitch::experiments
