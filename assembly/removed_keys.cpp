#include "assembly/removed_keys.hpp"

#include <array>
#include <charconv>
#include <string_view>

namespace tdswitch::assembly {
namespace {

// Commit 283707c is the last one that runs every variant below.
constexpr std::string_view kWhere = "see CHANGES.md; commit 283707c still runs it";

struct Removed {
  std::string_view key;
  std::string_view value;  // empty: the whole key
  std::string_view instead;  // what to do instead: "use ..." or "nothing replaces it: ..."
};

constexpr std::array kRemoved{
    Removed{"switch.scaled_a", "", "nothing replaces it: it went with switch.reward=scaled (the scales of reward (18) are switch.a, switch.d)"},
    Removed{"switch.scaled_d", "", "nothing replaces it: it went with switch.reward=scaled (the scales of reward (18) are switch.a, switch.d)"},
    Removed{"switch.scaled_range", "", "nothing replaces it: it went with switch.input=scaled"},
    Removed{"switch.explore_floor", "", "nothing replaces it: the bernoulli rule's p_on is not clamped"},
    Removed{"switch.learning_failure_cost", "",
            "nothing replaces it: a failure played learning costs switch.cost_on, a greedy one switch.failure_cost"},
    Removed{"switch.outcome_prior", "", "nothing replaces it: the HLP actor starts at zero"},
    Removed{"switch.outcome_excess", "", "nothing replaces it: switch.input=outcome sees the failure ratio itself"},
    Removed{"switch.adwin_scaled", "", "nothing replaces it: adwin watches the raw TD std"},
    Removed{"switch.guard", "",
            "nothing replaces it: the learned switch decides every episode (the rule alone is switch.mode=success-threshold)"},
    Removed{"switch_train.validation_shortfall_weight", "",
            "nothing replaces it: validation scores success, the learning cost and the reaction term"},
    Removed{"llp.review_restart", "", "nothing replaces it: a reviewed span learns on from the current weights"},
    Removed{"llp.review_probe_every", "", "nothing replaces it: llp.review_during judges a span that goes on"},
    Removed{"llp.deploy_review_probe_every", "", "nothing replaces it: llp.review_during judges a span that goes on"},
    Removed{"llp.review_probe_pairs", "", "nothing replaces it: the greedy probes went with llp.review_probe_every"},
    Removed{"llp.review_fallback", "",
            "use llp.review_fallback_in: true was training-and-deployment; false, with the default "
            "llp.deploy_fallback=true, was deployment"},
    Removed{"llp.deploy_fallback", "",
            "use llp.review_fallback_in: true was deployment, false none (with llp.review_fallback=true "
            "either was training-and-deployment)"},
    Removed{"switch.input", "scaled", "use switch.input=level (the TD statistics unscaled) or change"},
    Removed{"switch.input", "outcome-span", "use switch.input=outcome"},
    Removed{"switch.reward", "scaled", "use switch.reward=td"},
    Removed{"switch.reward", "anomaly", "use switch.reward=td"},
};

std::string message(const Removed& r) {
  const std::string what = r.value.empty() ? "key '" + std::string(r.key) + "'"
                                           : "value '" + std::string(r.value) + "' of key '" + std::string(r.key) + "'";
  return what + " was removed (" + std::string(kWhere) + "); " + std::string(r.instead);
}

bool negative_number(const std::string& text) {
  if (text.size() > 30) return false;  // quoted in the message as given: a short number only
  double v = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  return ec == std::errc() && end == text.data() + text.size() && v < 0.0;
}

}  // namespace

std::optional<std::string> removed_key(const std::string& key) {
  for (const Removed& r : kRemoved)
    if (r.value.empty() && r.key == key) return message(r);
  return std::nullopt;
}

std::optional<std::string> removed_value(const std::string& key, const std::string& value) {
  for (const Removed& r : kRemoved)
    if (!r.value.empty() && r.key == key && r.value == value) return message(r);
  // A negative llp.deploy_sigma meant "llp.sigma's value"; the key now holds its own number.
  if (key == "llp.deploy_sigma" && negative_number(value))
    return "value '" + value + "' of key 'llp.deploy_sigma' (\"use llp.sigma\") was removed (" + std::string(kWhere) +
           "); give the number itself, llp.sigma's value";
  return std::nullopt;
}

}  // namespace tdswitch::assembly
