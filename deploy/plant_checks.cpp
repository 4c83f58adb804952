#include "deploy/plant_checks.hpp"

#include <cmath>

namespace tdswitch::deploy {
bool same_run(const char* run, const std::string& expected) { return run != nullptr && expected == run; }

namespace {

// The run, then the position (episode, step) against the expected one, then a duplicate: the order
// in which the plant has always counted.
Verdict check_position(const Expected& e, const char* run, int episode, int step) {
  if (!same_run(run, e.run)) return Verdict::kWrongRun;
  if (episode != e.episode || step != e.step) {
    const bool ahead = episode > e.episode || (episode == e.episode && step > e.step);
    return ahead ? Verdict::kFuture : Verdict::kStale;
  }
  return e.taken ? Verdict::kDuplicate : Verdict::kTake;
}

}  // namespace

bool count(DropCounters& d, Verdict v) {
  switch (v) {
    case Verdict::kTake: return true;
    case Verdict::kWrongRun: ++d.wrong_run; break;
    case Verdict::kStale: ++d.stale; break;
    case Verdict::kFuture: ++d.future; break;
    case Verdict::kDuplicate: ++d.duplicate; break;
    case Verdict::kInvalid: ++d.invalid; break;
  }
  return false;
}

Verdict check_command(const Expected& e, const char* run, int episode, int step, double action, double action_min,
                      double action_max) {
  const Verdict v = check_position(e, run, episode, step);
  if (v != Verdict::kTake) return v;
  return std::isfinite(action) && action >= action_min && action <= action_max ? Verdict::kTake : Verdict::kInvalid;
}

Verdict check_report(const Expected& e, const char* run, int episode, double td_mean, double td_std,
                     std::int64_t td_count, std::int64_t steps, int last_step) {
  const Verdict v = check_position(e, run, episode, e.step);
  if (v != Verdict::kTake) return v;
  const bool valid = std::isfinite(td_mean) && std::isfinite(td_std) && td_std >= 0.0 && td_count >= 0 &&
                     td_count <= last_step && steps == last_step;
  return valid ? Verdict::kTake : Verdict::kInvalid;
}

Verdict check_decision(const Expected& e, const char* run, int episode, double hlp_output, double hlp_reward) {
  const Verdict v = check_position(e, run, episode, e.step);
  if (v != Verdict::kTake) return v;
  return std::isfinite(hlp_output) && std::isfinite(hlp_reward) ? Verdict::kTake : Verdict::kInvalid;
}

}  // namespace tdswitch::deploy
