#include "assembly/config.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

namespace tdswitch::app {
namespace {

KeySpec key(std::string name, KeyType type, std::string def, double lo, double hi, std::string doc) {
  KeySpec k;
  k.name = std::move(name);
  k.type = type;
  k.default_value = std::move(def);
  k.lo = lo;
  k.hi = hi;
  k.doc = std::move(doc);
  return k;
}
KeySpec integer_key(std::string name, std::int64_t def, double lo, double hi, std::string doc) {
  return key(std::move(name), KeyType::kInt, std::to_string(def), lo, hi, std::move(doc));
}
KeySpec real_key(std::string name, double def, double lo, double hi, std::string doc, bool lo_open = false) {
  KeySpec k = key(std::move(name), KeyType::kReal, fmt::format("{}", def), lo, hi, std::move(doc));
  k.lo_open = lo_open;
  return k;
}
KeySpec bool_key(std::string name, bool def, std::string doc) {
  return key(std::move(name), KeyType::kBool, def ? "true" : "false", 0, 0, std::move(doc));
}
KeySpec choice_key(std::string name, std::string def, std::vector<std::string> choices, std::string doc) {
  KeySpec k = key(std::move(name), KeyType::kChoice, std::move(def), 0, 0, std::move(doc));
  k.choices = std::move(choices);
  return k;
}

constexpr double kBig = 1e9;

// The same key with another default in the territory game.
KeySpec territory(KeySpec k, std::string territory_default) {
  k.territory_default = std::move(territory_default);
  return k;
}

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// A value or key as it is quoted in a message: a long one is cut and control characters are
// escaped (a YAML block scalar holds newlines), so that a 10 MB value gives a one-line error.
std::string quoted(const std::string& text) {
  constexpr size_t kMax = 60;
  std::string out;
  for (const char c : text.substr(0, kMax)) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') out += "\\n";
    else if (u < 0x20 || u == 0x7f) out += fmt::format("\\x{:02x}", u);
    else out += c;
  }
  if (text.size() <= kMax) return out;
  return fmt::format("{}... ({} characters)", out, text.size());
}

const KeySpec& spec_of(const std::string& key) {
  for (const auto& s : config_schema())
    if (s.name == key) return s;
  // Only an unknown key pays for the edit distances (a whole config file is a hundred look-ups).
  const KeySpec* nearest = nullptr;
  size_t best = 4;  // suggest only close spellings
  for (const auto& s : config_schema()) {
    // The distance is at least the difference in length: a 10 MB key costs no 10 MB rows.
    if ((s.name.size() > key.size() ? s.name.size() - key.size() : key.size() - s.name.size()) >= best) continue;
    const size_t d = edit_distance(s.name, key);
    if (d < best) best = d, nearest = &s;
  }
  throw ConfigError(fmt::format("config: unknown key '{}'{}; 'tdswitch config' lists every key", quoted(key),
                                nearest ? " (did you mean '" + nearest->name + "'?)" : ""));
}

std::string allowed(const KeySpec& s) {
  switch (s.type) {
    case KeyType::kInt: return fmt::format("an integer in [{}, {}]", s.lo, s.hi);
    case KeyType::kReal: return fmt::format("a number in {}{}, {}]", s.lo_open ? "(" : "[", s.lo, s.hi);
    case KeyType::kBool: return "true or false";
    case KeyType::kChoice: {
      std::string c;
      for (const auto& x : s.choices) c += (c.empty() ? "" : "|") + x;
      return "one of " + c;
    }
  }
  return "";
}

Config::Value parse(const KeySpec& s, const std::string& text, const std::string& origin) {
  auto fail = [&] {
    return ConfigError(fmt::format("config ({}): key '{}': value '{}' is not allowed; expected {}", origin, s.name,
                                   quoted(text), allowed(s)));
  };
  switch (s.type) {
    case KeyType::kInt: {
      std::int64_t v = 0;
      const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
      if (ec != std::errc() || end != text.data() + text.size() || v < s.lo || v > s.hi) throw fail();
      return v;
    }
    case KeyType::kReal: {
      double v = 0.0;
      const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
      if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v) || v < s.lo || v > s.hi ||
          (s.lo_open && v == s.lo))
        throw fail();
      return v;
    }
    case KeyType::kBool:
      if (text == "true") return true;
      if (text == "false") return false;
      throw fail();
    case KeyType::kChoice:
      for (const auto& c : s.choices)
        if (c == text) return text;
      throw fail();
  }
  throw fail();
}

std::string format_value(const Config::Value& v) {
  return std::visit(
      [](const auto& x) -> std::string {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, bool>) return x ? "true" : "false";
        else if constexpr (std::is_same_v<T, std::string>) return x;
        else if constexpr (std::is_same_v<T, double>) return fmt::format("{}", x);
        else return std::to_string(x);
      },
      v);
}

void load_node(Config& config, const YAML::Node& node, const std::string& prefix, const std::string& origin) {
  if (!node.IsMap())
    throw ConfigError(fmt::format("config ({}): '{}' must be a map of keys", origin, prefix.empty() ? "top level" : prefix));
  std::set<std::string> seen;
  for (const auto& item : node) {
    if (!item.first.IsScalar())
      throw ConfigError(fmt::format("config ({}): a key under '{}' is not a name", origin,
                                    prefix.empty() ? "top level" : quoted(prefix)));
    const std::string key = prefix.empty() ? item.first.Scalar() : prefix + "." + item.first.Scalar();
    if (!seen.insert(item.first.Scalar()).second)  // YAML forbids it; yaml-cpp would keep both silently
      throw ConfigError(fmt::format("config ({}): key '{}' is given twice", origin, quoted(key)));
    if (item.second.IsMap()) {
      load_node(config, item.second, key, origin);
    } else if (item.second.IsScalar()) {
      config.set(key, item.second.Scalar(), origin);
    } else {
      spec_of(key);  // unknown keys are named as such first
      throw ConfigError(fmt::format("config ({}): key '{}' must be a single value", origin, quoted(key)));
    }
  }
}

}  // namespace

const std::vector<KeySpec>& config_schema() {
  static const std::vector<KeySpec> schema = {
      integer_key("seed", 1, 0, 9.0e18, "run seed: every generator is derived from it"),
      // The hallway (docs/design.md 2).
      real_key("hallway.length", 15, 1, 1000, "hallway length, m (paper)", true),
      real_key("hallway.dt", 0.01, 0, 1, "integration step, s (paper)", true),
      real_key("hallway.horizon", 30, 0, 1e6, "episode horizon, s (paper)", true),
      real_key("hallway.force_max", 2, 0, 1000, "actions are clipped to [-force_max, force_max] N", true),
      real_key("hallway.start_max", 5, 0, 1000, "starts x ~ U[0, start_max] m"),
      real_key("hallway.tolerance", 0.25, 0, 1000, "success: every agent within this of the end, m"),
      real_key("hallway.w", 0.98, 0, 1, "weight of progress against togetherness in reward (10) (paper)"),
      real_key("hallway.reward_success", 15, -kBig, kBig, "terminal reward to both on success (paper)"),
      real_key("hallway.reward_alone", 3, -kBig, kBig, "terminal reward to an agent at the end alone (paper)"),
      real_key("hallway.mass", 1, 0.1, 3, "default mass m, kg (paper)"),
      real_key("hallway.friction", 0.1, 0.01, 0.5, "default friction b (paper)"),
      integer_key("hallway.mfs", 7, 2, 51, "membership functions per LLP input (paper: 7, 2401 rules)"),
      real_key("hallway.velocity_min", -1, -1000, 0, "LLP velocity inputs range from velocity_min ..."),
      real_key("hallway.velocity_max", 3, 0, 1000, "... to velocity_max, m/s", true),
      real_key("hallway.partner_range", 5, 0, 1000, "partner distance input range [-r, r], m", true),
      // The LLP (docs/design.md 2.4, paper).
      territory(real_key("llp.alpha", 0.5, 0, 10, "LLP critic rate (paper; territory 0.1)"), "0.1"),
      territory(real_key("llp.beta", 0.3, 0, 10, "LLP actor rate (paper; territory 0.05)"), "0.05"),
      territory(real_key("llp.sigma", 0.9, 0, 100, "LLP exploration noise (paper; territory 0.5)"), "0.5"),
      territory(real_key("llp.deploy_sigma", 0.6, -1, 100,
                         "LLP exploration noise while it learns deployed (*-deploy runs and the deployed controllers); "
                         "pretraining and switch training use llp.sigma; negative: llp.sigma (territory -1)"),
                "-1"),
      bool_key("llp.deploy_fallback", true,
               "llp.review_fallback while the LLP learns deployed only (*-deploy runs and the deployed controllers; "
               "switch training's LLP then learns without it)"),
      territory(real_key("llp.gamma", 0.995, 0, 1, "LLP discount (paper; territory 0.7)"), "0.7"),
      // The span review (controllers/span_review.hpp; ours): undo a learning span that lowered the return.
      territory(integer_key("llp.review_after", 20, 0, 1e6,
                            "greedy episodes after a learning span that judge it; 0: no review (territory 0)"),
                "0"),
      integer_key("llp.review_before", 10, 1, 1e6, "greedy episodes before a span: the mean return it must hold"),
      real_key("llp.review_margin", 1.5, 0, kBig, "a span is undone when its after-mean return is this far below"),
      bool_key("llp.review_during", true, "also undo a span that goes on, when its last learning returns fall below its first"),
      bool_key("llp.review_restart", false,
               "a reviewed span learns from the deployed LLP's weights, not the current ones (undone: back to these)"),
      bool_key("llp.review_fallback", false,
               "a reviewed span whose first llp.review_after learning returns fall below the median greedy level "
               "learns on from the deployed LLP's weights (llp.review_restart overrides it)"),
      integer_key("llp.review_probe_every", 0, 0, 1e6,
                  "a span that goes on is judged by greedy probes: every this-many-th episode it would learn, it plays "
                  "its current weights and then its start weights greedily, and goes back to its start when the "
                  "current ones fall llp.review_margin below (replaces llp.review_during's check); 0: no probes"),
      integer_key("llp.review_probe_pairs", 3, 1, 1e6, "probe pairs whose mean returns judge a span"),
      integer_key("llp.deploy_review_probe_every", -1, -1, 1e6,
                  "llp.review_probe_every while the LLP learns deployed (*-deploy runs and the deployed controllers); "
                  "-1: llp.review_probe_every (measured with 5: docs/results/outcome-switch.md, ninth round)"),
      // The territory (docs/design.md 3).
      real_key("territory.field", 10, 0, 1000, "the field is [0, field]^2", true),
      real_key("territory.dt", 0.1, 0, 1, "integration step, s (paper)", true),
      real_key("territory.horizon", 100, 0, 1e6, "episode horizon, s (paper)", true),
      real_key("territory.steer_max", 0.7853981633974483, 0, 1.5, "steering angle clipped to [-max, max], rad", true),
      real_key("territory.capture_radius", 0.5, 0, 100, "the defender wins within this distance of the invader", true),
      real_key("territory.goal_radius", 0.5, 0, 100, "the invader wins within this distance of the target", true),
      real_key("territory.min_separation", 2, 0, 100, "start: invader, defender and target pairwise this far apart"),
      real_key("territory.w_invader", 0.5, 0, 1, "W_I of reward (12)"),
      real_key("territory.w_defender", 0.5, 0, 1, "W_D of reward (13)"),
      real_key("territory.v_invader", 1, 0.6, 1.4, "default invader speed (paper range 0.6-1.4)"),
      real_key("territory.v_defender", 1, 0.6, 1.4, "default defender speed"),
      real_key("territory.l_invader", 1, 0.25, 1.5, "default invader L of (11) (paper range 0.25-1.5)"),
      real_key("territory.l_defender", 1, 0.25, 1.5, "default defender L"),
      integer_key("territory.mfs", 11, 2, 51, "membership functions per LLP input (paper: 11, 14641 rules)"),
      // Environment schedule (docs/design.md 5.2).
      choice_key("env.schedule", "default", {"default", "fixed", "fig6", "hard", "shifts", "random"},
                 "default: fixed for pretrain, random for switch-train, hard (hallway) or shifts (territory) for deploy"),
      integer_key("env.change_every", 1000, 1, 1e9, "random schedule: episodes between changes (deploy; see switch_train.change_every)"),
      real_key("env.mass_min", 0.1, 0.1, 3, "random schedule: mass range, kg ..."),
      real_key("env.mass_max", 3, 0.1, 3, "... (paper: up to 3)"),
      real_key("env.friction_min", 0.01, 0.01, 0.5, "random schedule: friction range ..."),
      real_key("env.friction_max", 0.5, 0.01, 0.5, "..."),
      real_key("env.speed_min", 0.6, 0.6, 1.4, "random territory schedule: speed range ... (paper)"),
      real_key("env.speed_max", 1.4, 0.6, 1.4, "..."),
      real_key("env.l_min", 0.25, 0.25, 1.5, "random territory schedule: L range ... (paper)"),
      real_key("env.l_max", 1.5, 0.25, 1.5, "..."),
      integer_key("env.seed", 0, 0, 9.0e18, "random schedule seed; 0 = derived from the run seed"),
      // The learning switch (docs/design.md 4).
      choice_key("switch.mode", "learned",
                 {"learned", "off", "on", "threshold", "oracle", "scaled-threshold", "cusum", "page-hinkley", "adwin",
                  "success-threshold"},
                 "learned: the HLP decides; off: LLP learning never; on: always; threshold: on while the "
                 "filtered TD std exceeds switch.threshold; oracle: on for the first switch.min_on episodes "
                 "after each scheduled change (a reference that knows the schedule); change detectors, "
                 "calibrated on the LLP, each on for switch.detector_span episodes when it fires: "
                 "scaled-threshold (filtered TD std > switch.scaled_threshold x calibrated median), cusum, "
                 "page-hinkley (on the TD std standardised by the calibrated median and spread), adwin "
                 "(on the raw TD std); success-threshold: on while the success ratio of the last "
                 "switch.success_window episodes is below the LLP's calibrated greedy success minus "
                 "switch.success_margin"),
      territory(choice_key("switch.scope", "team", {"agent", "team"},
                 "agent: one switch per agent (paper); team: one switch for all agents (hallway)"), "agent"),
      choice_key("switch.team_combine", "mean", {"mean", "worst"},
                 "team switch input: the agents' TD statistics averaged, or those of the agent with the largest std"),
      real_key("switch.threshold", 0.12, 0, 1e6, "threshold baseline: learning on while the filtered TD std exceeds it"),
      // Tuned on the LLPs of pretraining seeds 1-5 for its own best success (docs/switch.md).
      integer_key("switch.success_window", 10, 1, 100000, "success-threshold: episodes of the success ratio"),
      real_key("switch.success_margin", 0.2, 0, 1,
               "success-threshold: on while the success ratio is below the calibrated greedy success minus this"),
      // Change-detector baselines (docs/design.md 4.7; laws in switch/change_detectors.hpp).
      integer_key("switch.detector_span", 20, 1, 1e9,
                  "change detectors: learning episodes after an alarm; the detector is frozen during them "
                  "and restarts from scratch after"),
      real_key("switch.scaled_threshold", 6, 0, 1e6,
               "scaled-threshold: on when the switch.filter-filtered TD std exceeds this x the calibrated "
               "median TD std", true),
      // z is skewed: greedy nominal episodes gave mean z 1.4-1.8 and single-episode spikes up to z ~30
      // (two LLPs), so k sits above the in-control mean and h, lambda above one spike; a broken
      // environment gives z ~8-20 per episode, an alarm within a few episodes.
      real_key("switch.cusum_k", 2, 0, 1e6,
               "cusum: drift k of S = max(0, S + z - k), z = (TD std - median) / spread (calibrated)"),
      real_key("switch.cusum_h", 100, 0, 1e6, "cusum: alarm when S > h", true),
      real_key("switch.ph_delta", 1, 0, 1e6, "page-hinkley: tolerated deviation delta of z from its running mean"),
      real_key("switch.ph_lambda", 50, 0, 1e6,
               "page-hinkley: alarm when either cumulative deviation exceeds lambda (river's default)", true),
      real_key("switch.adwin_delta", 0.002, 0, 0.5, "adwin: confidence delta of the cut bound (Bifet & Gavalda 2007)", true),
      bool_key("switch.adwin_scaled", false,
               "adwin: watch the TD std in units of its calibrated median instead of the raw std (the cut "
               "bound's 2/3 term assumes values in [0, 1]; raw TD stds of ~0.03 make ADWIN slow)"),
      choice_key("switch.rule", "bernoulli", {"paper", "bernoulli"},
                 "paper: on iff u + N(0, sigma) > 0; bernoulli: on with p = 1/(1 + e^-u)"),
      territory(integer_key("switch.mfs", 7, 2, 51, "membership functions per HLP input (paper: 7; territory 11)"), "11"),
      real_key("switch.mu_range", 0.02, 0, 1e6, "HLP TD-mean input range [-r, r]", true),
      real_key("switch.sigma_max", 0.3, 0, 1e6, "HLP TD-std input range [0, max]", true),
      real_key("switch.a", 0.01, 0, 1e6, "reward (18) scale of the TD mean", true),
      real_key("switch.d", 0.05, 0, 1e6, "reward (18) scale of the TD std", true),
      territory(real_key("switch.cost_on", 0.1, 0, 1e6, "cost subtracted from the reward of a learning episode "
                         "(territory: 1.5)"), "1.5"),
      territory(real_key("switch.filter", 0.5, 0, 0.999, "exponential TD filter factor lambda; 0 = off (territory: 0.95)"),
                "0.95"),
      territory(integer_key("switch.min_on", 1, 1, 1e9,
                  "learned and threshold switches: once learning is switched on it stays on for at least this "
                  "many episodes (a learning span; 1 = decide every episode; territory: 100); oracle: the span "
                  "after each change"), "100"),
      territory(choice_key("switch.input", "outcome", {"level", "change", "scaled", "outcome", "outcome-span"},
                 "what the HLP (and threshold) sees: level: the filtered TD mean and std; change: their z-scores "
                 "(switch.filter-filtered minus a switch.baseline-filtered baseline, over its spread; territory); scaled: the "
                 "filtered TD mean and std in units of the LLP's calibrated spread, per mode (learning on or off); "
                 "outcome: the failure ratio of the last switch.outcome_window episodes and the filtered TD std "
                 "(hallway default; configs/td-switch.yaml restores level); outcome-span: the failure ratio and "
                 "the share of the last 5 x switch.outcome_window episodes played learning"),
                "change"),
      territory(choice_key("switch.reward", "outcome", {"td", "scaled", "anomaly", "outcome"},
                 "td: reward (18) on the raw TD statistics (scales switch.a, switch.d); scaled: on the standardised "
                 "ones (scales switch.scaled_a, switch.scaled_d; needs switch.calibrate); anomaly: scaled, but a "
                 "learning episode is not charged for its TD std (learning pays while the std is anomalous); outcome: "
                 "1 for a success (minus switch.cost_on when learning), -switch.failure_cost for a failure played "
                 "greedily, -switch.cost_on for one played learning (hallway default)"), "td"),
      integer_key("switch.outcome_window", 10, 1, 100000, "switch.input=outcome: episodes of the failure ratio"),
      real_key("switch.failure_cost", 1, 0, 1e6, "switch.reward=outcome: charge of a failure played with learning off"),
      real_key("switch.learning_failure_cost", 0, 0, 1e6,
               "switch.reward=outcome: charge of a failure played learning, beside switch.cost_on"),
      choice_key("switch.guard", "none", {"none", "floor", "floor-quiet", "floor-hold", "floor-veto"},
                 "learned switch: none: the HLP decides every episode; floor: learning is on while the "
                 "success-threshold rule (switch.success_window, switch.success_margin) says so, the HLP "
                 "decides elsewhere; floor-quiet: floor, and learning is off while none of the last "
                 "switch.success_window episodes failed; floor-hold: learning starts only by the floor, and once the "
                 "floor lets go the HLP decides whether it goes on (off is then off until the floor fires again); "
                 "floor-veto: learning is off outside the floor, and the HLP decides inside it"),
      bool_key("switch.outcome_excess", false,
               "switch.input=outcome: the failure ratio above the LLP's calibrated greedy failure rate (clamped at 0)"),
      real_key("switch.outcome_prior", 0, 0, 5,
               "switch.input=outcome: the HLP actor starts at u = this x (2 f - 1) over the failure ratio f (0: at zero)"),
      real_key("switch.explore_floor", 0, 0, 0.49,
               "bernoulli rule in switch training: the probability of either decision is at least this"),
      real_key("switch.scaled_a", 3, 0, 1e6, "switch.reward=scaled: scale of the standardised TD mean", true),
      real_key("switch.scaled_d", 3, 0, 1e6, "switch.reward=scaled: scale of the standardised TD std", true),
      real_key("switch.scaled_range", 10, 0, 1e6, "switch.input=scaled: HLP inputs range over [-r, r] spreads", true),
      real_key("switch.baseline", 0.995, 0, 0.999999, "switch.input=change: lambda of the slow baseline filter", true),
      real_key("switch.change_range", 1, 0, 1e6, "switch.input=change: HLP inputs range over [-r, r]", true),
      territory(real_key("switch.gamma", 0.9, 0, 1, "HLP discount (paper: 1; territory 0.995)"), "0.995"),
      territory(real_key("switch.alpha", 0.1, 0, 10, "HLP critic rate (territory, paper: 1.0)"), "1"),
      territory(real_key("switch.beta", 0.3, 0, 10, "HLP actor rate (0.05 at first; territory, paper: 0.5)"), "0.5"),
      real_key("switch.sigma", 0.5, 0, 100, "HLP exploration noise of the paper rule (paper)"),
      real_key("switch.weight_clip", 5, 0, 1e6, "HLP actor weights clipped to [-c, c]; 0 = no clip"),
      bool_key("switch.calibrate", true, "set the HLP input ranges and a, d from greedy episodes of the LLP"),
      integer_key("switch.calibration_episodes", 300, 2, 1e7, "greedy episodes played to calibrate"),
      real_key("switch.calibration_sigma_range", 10, 0, 1e6, "calibrated sigma_max = this x median TD std", true),
      real_key("switch.calibration_mu_range", 2, 0, 1e6, "calibrated mu_range = this x median TD std", true),
      real_key("switch.calibration_a", 1, 0, 1e6, "calibrated a = this x median TD std", true),
      real_key("switch.calibration_d", 3, 0, 1e6, "calibrated d = this x median TD std", true),
      // Experiments (docs/design.md 5).
      integer_key("pretrain.episodes", 50000, 1, 1e9, "pretrain episodes (paper)"),
      integer_key("pretrain.eval_episodes", 200, 0, 1e9, "greedy evaluation episodes after pretraining"),
      territory(integer_key("pretrain.checkpoint_every", 2500, 0, 1e9,
                  "validate the greedy policy every N episodes and keep the best; 0 = keep the last "
                  "(territory: 0, self-play has no success to validate)"), "0"),
      integer_key("pretrain.checkpoint_episodes", 100, 1, 1e9, "greedy validation episodes per checkpoint"),
      territory(integer_key("switch_train.episodes", 80000, 1, 1e9, "switch-train episodes (paper; territory 50000)"), "50000"),
      territory(integer_key("switch_train.change_every", 200, 1, 1e9,
                  "switch training's random schedule: episodes between changes (paper: 1000)"), "1000"),
      territory(bool_key("switch_train.reset_llp", true,
                         "reset the LLP to its pretrained weights at each change (territory: off, Fig. 7 "
                         "compares the modes on one continuing run)"), "false"),
      territory(integer_key("switch_train.validate_every", 5000, 0, 1e9,
                  "deploy the frozen switch on a validation schedule every N episodes and keep the best; 0 = keep "
                  "the last (of the best candidate) (territory: 0, its sides have no success to validate)"), "0"),
      integer_key("switch_train.validation_episodes", 3000, 1, 1e9, "episodes of each validation run"),
      integer_key("switch_train.validation_change_every", 250, 1, 1e9, "validation schedule: a change every N episodes"),
      territory(integer_key("switch_train.candidates", 3, 1, 100,
                  "switches trained from independent streams; the best validated checkpoint of all is kept "
                  "(territory: 1)"), "1"),
      territory(bool_key("switch_train.validation_screen", true,
               "validation changes screened against the LLP: alternately ones that break it (greedy success "
               "< 0.95) and ones that do not (territory: off)"), "false"),
      integer_key("switch_train.screen_episodes", 20, 1, 1e6, "greedy episodes that screen one validation change"),
      real_key("switch_train.validation_learning_cost", 0.1, 0, 1e6,
               "validation score = success - this x fraction of episodes with learning on (+ the reaction term)"),
      real_key("switch_train.validation_reaction_weight", 0.1, 0, 1e6,
               "validation score + this x the share of screened breaking changes reacted to within 20 episodes"),
      real_key("switch_train.validation_shortfall_weight", 0, 0, 1e6,
               "validation score - this x the mean over the validation segments of how far the switch's tail "
               "(success of the last 100 episodes) falls below the better of `off`'s and `on`'s on the same schedule"),
      territory(integer_key("deploy.episodes", 2000, 1, 1e9, "deploy episodes (hallway: paper; territory: the shifts schedule)"), "2500"),
      bool_key("deploy.deadline_qos", false,
               "real time: the DDS deadline QoS (= the period) on AgentObservation and AgentCommand; off, Cyclone "
               "keeps no deadline timers (about 70 us less per 100 Hz round trip) and the plant still counts its "
               "deadline misses"),
      choice_key("deploy.plant_delivery", "listener", {"listener", "waitset"},
                 "lockstep: the plant plays each step on Cyclone's receive thread as the last command arrives "
                 "(listener: one thread hand-off less per exchange), or on its own thread woken by a waitset; "
                 "real time always uses the waitset (the plant sleeps to its tick)"),
      integer_key("auto.pretrain_episodes", 50000, 1, 1e9,
                  "budget for pretraining an LLP a run needs when no --llp is given"),
      territory(integer_key("auto.switch_train_episodes", 80000, 1, 1e9,
                  "budget for training an HLP a deploy run needs when no --hlp is given"), "50000"),
  };
  return schema;
}

Config::Config(const std::string& game) : game_(game) {
  if (game != "hallway" && game != "territory") throw ConfigError("config: unknown game '" + game + "'");
  for (const auto& s : config_schema()) {
    const std::string& def = game == "territory" && !s.territory_default.empty() ? s.territory_default : s.default_value;
    values_[s.name] = parse(s, def, "default");
  }
}

const char* game_name(Game game) { return game == Game::kHallway ? "hallway" : "territory"; }

Experiment parse_experiment(const std::string& name) {
  constexpr std::pair<Stage, const char*> kStages[] = {
      {Stage::kPretrain, "-pretrain"}, {Stage::kSwitchTrain, "-switch-train"}, {Stage::kDeploy, "-deploy"}};
  std::string known;
  for (const Game game : {Game::kHallway, Game::kTerritory})
    for (const auto& [stage, suffix] : kStages) {
      const std::string candidate = std::string(game_name(game)) + suffix;
      if (name == candidate) return {game, stage};
      known += (known.empty() ? "" : ", ") + candidate;
    }
  throw std::invalid_argument("unknown experiment '" + name + "' (known: " + known + ")");
}

std::string game_of_experiment(const std::string& experiment) { return game_name(parse_experiment(experiment).game); }

const std::vector<std::string>& experiment_names() {
  static const std::vector<std::string> names{"hallway-pretrain",   "hallway-switch-train",   "hallway-deploy",
                                              "territory-pretrain", "territory-switch-train", "territory-deploy"};
  return names;
}

std::string episodes_key(const std::string& experiment) {
  switch (parse_experiment(experiment).stage) {  // refuses an unknown experiment
    case Stage::kPretrain: return "pretrain.episodes";
    case Stage::kSwitchTrain: return "switch_train.episodes";
    case Stage::kDeploy: break;
  }
  return "deploy.episodes";
}

bool resumable(const std::string& experiment) { return parse_experiment(experiment).stage != Stage::kSwitchTrain; }

void Config::set(const std::string& key, const std::string& text, const std::string& origin) {
  const KeySpec& s = spec_of(key);
  values_[key] = parse(s, text, origin);
}

void Config::set_assignment(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError(fmt::format("config (--set): '{}' is not of the form key=value", quoted(assignment)));
  set(assignment.substr(0, eq), assignment.substr(eq + 1), "--set");
}

namespace {

void load_root(Config& config, const YAML::Node& root, const std::string& origin) {
  if (root.IsNull()) return;  // an empty file changes nothing
  try {
    load_node(config, root, "", origin);
  } catch (const YAML::Exception& e) {  // e.g. a value yaml-cpp cannot convert: name the file
    throw ConfigError(fmt::format("config ({}): {}", origin, e.what()));
  }
}

}  // namespace

void Config::load_yaml_file(const std::filesystem::path& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path.string());
  } catch (const YAML::BadFile&) {
    throw ConfigError(fmt::format("config: cannot read file '{}'", path.string()));
  } catch (const YAML::Exception& e) {
    throw ConfigError(fmt::format("config ({}): not valid YAML: {}", path.string(), e.what()));
  }
  load_root(*this, root, path.string());
}

void Config::load_yaml_text(const std::string& text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(fmt::format("config ({}): not valid YAML: {}", origin, e.what()));
  }
  load_root(*this, root, origin);
}

const Config::Value& Config::get(const std::string& key) const {
  const auto it = values_.find(key);
  if (it == values_.end()) throw ConfigError("config: unknown key '" + key + "'");
  return it->second;
}

std::int64_t Config::integer(const std::string& key) const { return std::get<std::int64_t>(get(key)); }

double Config::real(const std::string& key) const {
  const Value& v = get(key);
  if (const auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  return std::get<double>(v);
}

bool Config::flag(const std::string& key) const { return std::get<bool>(get(key)); }
const std::string& Config::choice(const std::string& key) const { return std::get<std::string>(get(key)); }

std::string Config::to_yaml(bool with_docs) const {
  // Keys are emitted in schema order, grouped by their first component.
  std::string out;
  std::string group;
  for (const auto& s : config_schema()) {
    const auto dot = s.name.find('.');
    const std::string head = dot == std::string::npos ? "" : s.name.substr(0, dot);
    const std::string leaf = dot == std::string::npos ? s.name : s.name.substr(dot + 1);
    if (head != group) {
      group = head;
      if (!head.empty()) out += head + ":\n";
    }
    const std::string indent = head.empty() ? "" : "  ";
    std::string value = format_value(values_.at(s.name));
    if (with_docs)
      out += fmt::format("{}{}: {}  # {} ({})\n", indent, leaf, value, s.doc, allowed(s));
    else
      out += fmt::format("{}{}: {}\n", indent, leaf, value);
  }
  return out;
}

}  // namespace tdswitch::app
