#include "deploy/controller_protocol.hpp"

#include <algorithm>
#include <cmath>

namespace tdswitch::deploy {

ControllerProtocol::ControllerProtocol(controllers::LlpAgent& agent, int observation_size, bool steps_may_skip)
    : agent_(agent), size_(static_cast<std::size_t>(observation_size)), deferred_values_(size_) {
  steps_may_skip_ = steps_may_skip;
}

bool ControllerProtocol::start(int episode, bool learning) {
  if (episode <= started_) {
    ++(episode == started_ && learning == learning_ ? drops_.duplicate : drops_.stale);
    return false;
  }
  if (episode != started_ + 1 || reported_ < started_) {
    ++drops_.future;  // far ahead, or while this episode is still being played
    return false;
  }
  started_ = episode;
  last_step_ = -1;
  learning_ = learning;
  agent_.start_episode(learning);
  return true;
}

namespace {

// What the LLP may be fed: finite inputs and reward, and a status the driver sends (kFirst exactly
// at step 0).
bool well_formed(const Observation& o) {
  if (static_cast<std::uint8_t>(o.status) > static_cast<std::uint8_t>(msg::StepStatus::kTimeout)) return false;
  if (o.step < 0 || (o.step == 0) != (o.status == msg::StepStatus::kFirst)) return false;
  if (!(std::fabs(o.reward) <= ControllerProtocol::kMaxReward)) return false;  // NaN too
  return std::all_of(o.values.begin(), o.values.end(), [](double v) { return std::isfinite(v); });
}

}  // namespace

Reply ControllerProtocol::observe(const Observation& o) {
  if (!well_formed(o) || o.values.size() != size_) {
    ++drops_.invalid;  // never applied: a NaN input would end the LLP (the fuzzy partition refuses it)
    return Reply::kDrop;
  }
  if (o.episode > started_ + 1 || (o.episode == started_ + 1 && reported_ < started_)) {
    ++drops_.future;  // not kept: it must not displace the next episode's genuine first observation
    return Reply::kDrop;
  }
  if (o.episode == started_ + 1) {
    std::copy(o.values.begin(), o.values.end(), deferred_values_.begin());
    deferred_ = o;
    deferred_.values = deferred_values_;
    have_deferred_ = true;
    return Reply::kDeferred;
  }
  return handle(o);
}

std::optional<Reply> ControllerProtocol::replay_deferred() {
  if (!have_deferred_ || deferred_.episode > started_) return std::nullopt;
  have_deferred_ = false;
  return handle(deferred_);
}

Reply ControllerProtocol::handle(const Observation& o) {
  if (o.episode != started_) {
    ++drops_.stale;
    return Reply::kDrop;
  }
  if (o.step == last_step_ && o.step == command_.step && o.episode == command_.episode) return Reply::kResend;
  if (o.step <= last_step_ || reported_ >= o.episode) {
    ++drops_.stale;  // an older step, or any step after the episode's last
    return Reply::kDrop;
  }
  if (o.step != last_step_ + 1 && !steps_may_skip_) {
    ++drops_.future;  // skips a step: the plant never does in lockstep
    return Reply::kDrop;
  }
  last_step_ = o.step;
  command_.episode = o.episode;
  command_.step = o.step;
  command_.action = agent_.observe(o.values, o.reward, o.status);
  command_.td = agent_.last_td();
  if (!msg::episode_over(o.status) || reported_ >= o.episode) return Reply::kCommand;
  report_ = Report{o.episode, o.step, agent_.td_summary(), learning_};
  reported_ = o.episode;
  if (on_reported_) on_reported_(o.episode);
  return Reply::kCommandAndReport;
}

}  // namespace tdswitch::deploy
