#include "deploy/controller_protocol.hpp"

#include <algorithm>
#include <cmath>

namespace tdswitch::deploy {

ControllerProtocol::ControllerProtocol(controllers::LlpAgent& agent, int observation_size)
    : agent_(agent), size_(static_cast<std::size_t>(observation_size)), deferred_values_(size_) {}

bool ControllerProtocol::start(int episode, bool learning) {
  if (episode <= started_) return false;
  started_ = episode;
  last_step_ = -1;
  learning_ = learning;
  agent_.start_episode(learning);
  return true;
}

namespace {

// What the LLP may be fed: finite inputs, a reward within kMaxReward, and a status the driver sends.
bool well_formed(const Observation& o) {
  if (static_cast<std::uint8_t>(o.status) > static_cast<std::uint8_t>(msg::StepStatus::kTimeout)) return false;
  if (!(std::fabs(o.reward) <= ControllerProtocol::kMaxReward)) return false;  // NaN too
  return std::all_of(o.values.begin(), o.values.end(), [](double v) { return std::isfinite(v); });
}

}  // namespace

Reply ControllerProtocol::observe(const Observation& o) {
  if (!well_formed(o)) {
    ++invalid_;  // never applied: a NaN input would end the LLP (the fuzzy partition refuses it)
    return Reply::kDrop;
  }
  if (o.episode > started_ && o.values.size() == size_) {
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
  if (o.episode != started_ || o.values.size() != size_) {
    ++dropped_;
    return Reply::kDrop;
  }
  if (o.step == last_step_ && o.step == command_.step && o.episode == command_.episode) return Reply::kResend;
  if (o.step <= last_step_) {
    ++dropped_;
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
  return Reply::kCommandAndReport;
}

}  // namespace tdswitch::deploy
