#include "assembly/parameters.hpp"

#include "assembly/key_visitors.hpp"

namespace tdswitch::assembly {
namespace {

using learning_switch::DecisionRule;
using learning_switch::SwitchInputKind;
using learning_switch::SwitchRewardKind;
using learning_switch::TeamCombine;

constexpr double kBig = 1e9;

// The hallway (docs/design.md 2).
template <class V>
void describe_hallway(V& v, Parameters& x) {
  auto& h = x.hallway;
  v.real("hallway.length", h.game.length, {.def = 15, .lo = 1, .hi = 1000, .lo_open = true},
         "hallway length, m (paper)");
  v.real("hallway.dt", h.game.dt, {.def = 0.01, .lo = 0, .hi = 1, .lo_open = true}, "integration step, s (paper)");
  v.real("hallway.horizon", h.horizon, {.def = 30, .lo = 0, .hi = 1e6, .lo_open = true}, "episode horizon, s (paper)");
  v.real("hallway.force_max", h.game.force_max, {.def = 2, .lo = 0, .hi = 1000, .lo_open = true},
         "actions are clipped to [-force_max, force_max] N");
  v.real("hallway.start_max", h.game.start_max, {.def = 5, .lo = 0, .hi = 1000}, "starts x ~ U[0, start_max] m");
  v.real("hallway.tolerance", h.game.tolerance, {.def = 0.25, .lo = 0, .hi = 1000},
         "success: every agent within this of the end, m");
  v.real("hallway.w", h.game.w, {.def = 0.98, .lo = 0, .hi = 1},
         "weight of progress against togetherness in reward (10) (paper)");
  v.real("hallway.reward_success", h.game.reward_success, {.def = 15, .lo = -kBig, .hi = kBig},
         "terminal reward to both on success (paper)");
  v.real("hallway.reward_alone", h.game.reward_alone, {.def = 3, .lo = -kBig, .hi = kBig},
         "terminal reward to an agent at the end alone (paper)");
  v.real("hallway.mass", h.mass, {.def = 1, .lo = 0.1, .hi = 3}, "default mass m, kg (paper)");
  v.real("hallway.friction", h.friction, {.def = 0.1, .lo = 0.01, .hi = 0.5}, "default friction b (paper)");
  v.integer("hallway.mfs", h.mfs, {.def = 7, .lo = 2, .hi = 51},
            "membership functions per LLP input (paper: 7, 2401 rules)");
  v.real("hallway.velocity_min", h.velocity_min, {.def = -1, .lo = -1000, .hi = 0},
         "LLP velocity inputs range from velocity_min ...");
  v.real("hallway.velocity_max", h.velocity_max, {.def = 3, .lo = 0, .hi = 1000, .lo_open = true},
         "... to velocity_max, m/s");
  v.real("hallway.partner_range", h.partner_range, {.def = 5, .lo = 0, .hi = 1000, .lo_open = true},
         "partner distance input range [-r, r], m");
}

// The LLP (docs/design.md 2.4, paper).
template <class V>
void describe_llp(V& v, Parameters& x) {
  auto& p = x.llp.params;
  v.real("llp.alpha", p.learning.alpha, {.def = 0.5, .lo = 0, .hi = 10, .territory = 0.1},
         "LLP critic rate (paper; territory 0.1)");
  v.real("llp.beta", p.learning.beta, {.def = 0.3, .lo = 0, .hi = 10, .territory = 0.05},
         "LLP actor rate (paper; territory 0.05)");
  v.real("llp.sigma", p.sigma, {.def = 0.9, .lo = 0, .hi = 100, .territory = 0.5},
         "LLP exploration noise (paper; territory 0.5)");
  v.real("llp.deploy_sigma", x.llp.deploy_sigma, {.def = 0.6, .lo = 0, .hi = 100, .territory = 0.5},
         "LLP exploration noise while it learns deployed (*-deploy runs and the deployed controllers); "
         "pretraining and switch training use llp.sigma (territory 0.5, llp.sigma's)");
  v.real("llp.gamma", p.learning.gamma, {.def = 0.995, .lo = 0, .hi = 1, .territory = 0.7},
         "LLP discount (paper; territory 0.7)");
  // The span review (controllers/span_review.hpp; ours): undo a learning span that lowered the return.
  v.integer("llp.review_after", p.review.after, {.def = 20, .lo = 0, .hi = 1e6, .territory = 0},
            "greedy episodes after a learning span that judge it; 0: no review (territory 0)");
  v.integer("llp.review_before", p.review.before, {.def = 10, .lo = 1, .hi = 1e6},
            "greedy episodes before a span: the mean return it must hold");
  v.real("llp.review_margin", p.review.margin, {.def = 1.5, .lo = 0, .hi = kBig},
         "a span is undone when its after-mean return is this far below");
  v.flag("llp.review_during", p.review.during, {.def = true},
         "also undo a span that goes on, when its last learning returns fall below its first");
  v.choice("llp.review_fallback_in", x.llp.review_fallback_in,
           ChoiceKey<FallbackPhases>{.def = "deployment",
                                     .names = {{"none", FallbackPhases::kNone},
                                               {"deployment", FallbackPhases::kDeployment},
                                               {"training-and-deployment", FallbackPhases::kTrainingAndDeployment}}},
           "where a reviewed span whose first llp.review_after learning returns fall below the median greedy "
           "level learns on from the deployed LLP's weights: nowhere, only where the LLP learns deployed "
           "(*-deploy runs and the deployed controllers; switch training's LLP learns without it), or also "
           "in pretraining and switch training");
}

// The territory (docs/design.md 3).
template <class V>
void describe_territory(V& v, Parameters& x) {
  auto& t = x.territory;
  v.real("territory.field", t.game.field_size, {.def = 10, .lo = 0, .hi = 1000, .lo_open = true},
         "the field is [0, field]^2");
  v.real("territory.dt", t.game.dt, {.def = 0.1, .lo = 0, .hi = 1, .lo_open = true}, "integration step, s (paper)");
  v.real("territory.horizon", t.horizon, {.def = 100, .lo = 0, .hi = 1e6, .lo_open = true},
         "episode horizon, s (paper)");
  v.real("territory.steer_max", t.game.steer_max, {.def = 0.7853981633974483, .lo = 0, .hi = 1.5, .lo_open = true},
         "steering angle clipped to [-max, max], rad");
  v.real("territory.capture_radius", t.game.capture_radius, {.def = 0.5, .lo = 0, .hi = 100, .lo_open = true},
         "the defender wins within this distance of the invader");
  v.real("territory.goal_radius", t.game.goal_radius, {.def = 0.5, .lo = 0, .hi = 100, .lo_open = true},
         "the invader wins within this distance of the target");
  v.real("territory.min_separation", t.game.min_separation, {.def = 2, .lo = 0, .hi = 100},
         "start: invader, defender and target pairwise this far apart");
  v.real("territory.w_invader", t.game.w_invader, {.def = 0.5, .lo = 0, .hi = 1}, "W_I of reward (12)");
  v.real("territory.w_defender", t.game.w_defender, {.def = 0.5, .lo = 0, .hi = 1}, "W_D of reward (13)");
  v.real("territory.v_invader", t.v_invader, {.def = 1, .lo = 0.6, .hi = 1.4},
         "default invader speed (paper range 0.6-1.4)");
  v.real("territory.v_defender", t.v_defender, {.def = 1, .lo = 0.6, .hi = 1.4}, "default defender speed");
  v.real("territory.l_invader", t.l_invader, {.def = 1, .lo = 0.25, .hi = 1.5},
         "default invader L of (11) (paper range 0.25-1.5)");
  v.real("territory.l_defender", t.l_defender, {.def = 1, .lo = 0.25, .hi = 1.5}, "default defender L");
  v.integer("territory.mfs", t.mfs, {.def = 11, .lo = 2, .hi = 51},
            "membership functions per LLP input (paper: 11, 14641 rules)");
}

// Environment schedule (docs/design.md 5.2).
template <class V>
void describe_env(V& v, Parameters& x) {
  auto& e = x.env;
  v.choice("env.schedule", e.schedule,
           {.def = "default", .names = {"default", "fixed", "fig6", "hard", "shifts", "random"}},
           "default: fixed for pretrain, random for switch-train, hard (hallway) or shifts (territory) for deploy");
  v.integer("env.change_every", x.experiment.env_change_every, {.def = 1000, .lo = 1, .hi = 1e9},
            "random schedule: episodes between changes (deploy; see switch_train.change_every)");
  v.real("env.mass_min", e.mass_min, {.def = 0.1, .lo = 0.1, .hi = 3}, "random schedule: mass range, kg ...");
  v.real("env.mass_max", e.mass_max, {.def = 3, .lo = 0.1, .hi = 3}, "... (paper: up to 3)");
  v.real("env.friction_min", e.friction_min, {.def = 0.01, .lo = 0.01, .hi = 0.5},
         "random schedule: friction range ...");
  v.real("env.friction_max", e.friction_max, {.def = 0.5, .lo = 0.01, .hi = 0.5}, "...");
  v.real("env.speed_min", e.speed_min, {.def = 0.6, .lo = 0.6, .hi = 1.4},
         "random territory schedule: speed range ... (paper)");
  v.real("env.speed_max", e.speed_max, {.def = 1.4, .lo = 0.6, .hi = 1.4}, "...");
  v.real("env.l_min", e.l_min, {.def = 0.25, .lo = 0.25, .hi = 1.5}, "random territory schedule: L range ... (paper)");
  v.real("env.l_max", e.l_max, {.def = 1.5, .lo = 0.25, .hi = 1.5}, "...");
  v.integer("env.seed", e.seed, {.def = 0, .lo = 0, .hi = 9.0e18},
            "random schedule seed; 0 = derived from the run seed");
}

// The learning switch (docs/design.md 4): its modes and baselines.
// switch.mode's names, from the mode table.
ChoiceKey<SwitchMode> switch_mode_key() {
  ChoiceKey<SwitchMode> key{.def = std::string(learning_switch::switch_mode_name(SwitchMode::kLearned)), .names = {}};
  for (const auto& m : learning_switch::switch_modes()) key.names.emplace_back(std::string(m.name), m.mode);
  return key;
}

template <class V>
void describe_switch_modes(V& v, Parameters& x) {
  auto& s = x.switch_;
  v.choice("switch.mode", x.experiment.switch_.mode, switch_mode_key(),
           "learned: the HLP decides; off: LLP learning never; on: always; threshold: on while the "
           "filtered TD std exceeds switch.threshold; oracle: on for the first switch.oracle_span episodes "
           "after each scheduled change (a reference that knows the schedule); change detectors, "
           "calibrated on the LLP, each on for switch.detector_span episodes when it fires: "
           "scaled-threshold (filtered TD std > switch.scaled_threshold x calibrated median), cusum, "
           "page-hinkley (on the TD std standardised by the calibrated median and spread), adwin "
           "(on the raw TD std); success-threshold: on while the success ratio of the last "
           "switch.success_window episodes is below the LLP's calibrated greedy success minus "
           "switch.success_margin");
  v.choice("switch.scope", s.scope,
           ChoiceKey<SwitchScope>{.def = "team",
                                  .names = {{"agent", SwitchScope::kAgent}, {"team", SwitchScope::kTeam}},
                                  .territory = "agent"},
           "agent: one switch per agent (paper); team: one switch for all agents (hallway)");
  v.choice("switch.team_combine", s.team_combine,
           ChoiceKey<TeamCombine>{.def = "mean", .names = {{"mean", TeamCombine::kMean}, {"worst", TeamCombine::kWorst}}},
           "team switch input: the agents' TD statistics averaged, or those of the agent with the largest std");
  v.real("switch.threshold", x.experiment.switch_.threshold, {.def = 0.12, .lo = 0, .hi = 1e6},
         "threshold baseline: learning on while the filtered TD std exceeds it");
  // Tuned on the LLPs of pretraining seeds 1-5 for its own best success (docs/switch.md).
  v.integer("switch.success_window", x.experiment.switch_.success_window, {.def = 10, .lo = 1, .hi = 100000},
            "success-threshold: episodes of the success ratio");
  v.real("switch.success_margin", x.experiment.switch_.success_margin, {.def = 0.2, .lo = 0, .hi = 1},
         "success-threshold: on while the success ratio is below the calibrated greedy success minus this");
  v.integer("switch.oracle_span", x.experiment.switch_.oracle_span, {.def = 1, .lo = 1, .hi = 1e9, .territory = 100},
            "oracle: learning episodes after each scheduled change (territory: 100)");
}

// Change-detector baselines (docs/design.md 4.7; laws in switch/change_detectors.hpp).
template <class V>
void describe_switch_detectors(V& v, Parameters& x) {
  auto& d = x.switch_.detectors;
  v.integer("switch.detector_span", d.span, {.def = 20, .lo = 1, .hi = 1e9},
            "change detectors: learning episodes after an alarm; the detector is frozen during them "
            "and restarts from scratch after");
  v.real("switch.scaled_threshold", d.scaled_threshold, {.def = 6, .lo = 0, .hi = 1e6, .lo_open = true},
         "scaled-threshold: on when the switch.filter-filtered TD std exceeds this x the calibrated "
         "median TD std");
  // z is skewed: greedy nominal episodes gave mean z 1.4-1.8 and single-episode spikes up to z ~30
  // (two LLPs), so k sits above the in-control mean and h, lambda above one spike; a broken
  // environment gives z ~8-20 per episode, an alarm within a few episodes.
  v.real("switch.cusum_k", d.cusum_k, {.def = 2, .lo = 0, .hi = 1e6},
         "cusum: drift k of S = max(0, S + z - k), z = (TD std - median) / spread (calibrated)");
  v.real("switch.cusum_h", d.cusum_h, {.def = 100, .lo = 0, .hi = 1e6, .lo_open = true}, "cusum: alarm when S > h");
  v.real("switch.ph_delta", d.ph_delta, {.def = 1, .lo = 0, .hi = 1e6},
         "page-hinkley: tolerated deviation delta of z from its running mean");
  v.real("switch.ph_lambda", d.ph_lambda, {.def = 50, .lo = 0, .hi = 1e6, .lo_open = true},
         "page-hinkley: alarm when either cumulative deviation exceeds lambda (river's default)");
  v.real("switch.adwin_delta", d.adwin_delta, {.def = 0.002, .lo = 0, .hi = 0.5, .lo_open = true},
         "adwin: confidence delta of the cut bound (Bifet & Gavalda 2007)");
}

// The HLP: its decision rule, inputs and reward (docs/design.md 4).
template <class V>
void describe_switch_hlp(V& v, Parameters& x) {
  auto& s = x.switch_;
  auto& p = s.params;
  v.choice("switch.rule", p.rule,
           ChoiceKey<DecisionRule>{.def = "bernoulli",
                                   .names = {{"paper", DecisionRule::kPaper}, {"bernoulli", DecisionRule::kBernoulli}}},
           "paper: on iff u + N(0, sigma) > 0; bernoulli: on with p = 1/(1 + e^-u)");
  v.integer("switch.mfs", s.mfs, {.def = 7, .lo = 2, .hi = 51, .territory = 11},
            "membership functions per HLP input (paper: 7; territory 11)");
  v.real("switch.mu_range", x.experiment.switch_.mu_range, {.def = 0.02, .lo = 0, .hi = 1e6, .lo_open = true},
         "HLP TD-mean input range [-r, r]");
  v.real("switch.sigma_max", x.experiment.switch_.sigma_max, {.def = 0.3, .lo = 0, .hi = 1e6, .lo_open = true},
         "HLP TD-std input range [0, max]");
  v.real("switch.a", p.a, {.def = 0.01, .lo = 0, .hi = 1e6, .lo_open = true}, "reward (18) scale of the TD mean");
  v.real("switch.d", p.d, {.def = 0.05, .lo = 0, .hi = 1e6, .lo_open = true}, "reward (18) scale of the TD std");
  v.real("switch.cost_on", p.cost_on, {.def = 0.1, .lo = 0, .hi = 1e6, .territory = 1.5},
         "cost subtracted from the reward of a learning episode (territory: 1.5)");
  v.real("switch.filter", p.filter, {.def = 0.5, .lo = 0, .hi = 0.999, .territory = 0.95},
         "exponential TD filter factor lambda; 0 = off (territory: 0.95)");
  v.integer("switch.min_on", p.min_on, {.def = 1, .lo = 1, .hi = 1e9, .territory = 100},
            "learned and threshold switches: once learning is switched on it stays on for at least this "
            "many episodes (a learning span; 1 = decide every episode; territory: 100)");
  using In = SwitchInputKind;
  v.choice("switch.input", p.input,
           ChoiceKey<In>{.def = "outcome",
                         .names = {{"level", In::kLevel}, {"change", In::kChange}, {"outcome", In::kOutcome}},
                         .territory = "change"},
           "what the HLP (and threshold) sees: level: the filtered TD mean and std; change: their z-scores "
           "(switch.filter-filtered minus a switch.baseline-filtered baseline, over its spread; territory); "
           "outcome: the failure ratio of the last switch.outcome_window episodes and the filtered TD std "
           "(hallway default; configs/td-switch.yaml restores level)");
  using R = SwitchRewardKind;
  v.choice("switch.reward", p.reward,
           ChoiceKey<R>{.def = "outcome",
                        .names = {{"td", R::kTd}, {"outcome", R::kOutcome}},
                        .territory = "td"},
           "td: reward (18) on the raw TD statistics (scales switch.a, switch.d); outcome: 1 for a success "
           "(minus switch.cost_on when learning), -switch.failure_cost for a failure played greedily, "
           "-switch.cost_on for one played learning (hallway default)");
}

// The outcome input and reward, and the change input.
template <class V>
void describe_switch_outcome(V& v, Parameters& x) {
  auto& s = x.switch_;
  auto& p = s.params;
  v.integer("switch.outcome_window", p.outcome_window, {.def = 10, .lo = 1, .hi = 100000},
            "switch.input=outcome: episodes of the failure ratio");
  v.real("switch.failure_cost", p.failure_cost, {.def = 1, .lo = 0, .hi = 1e6},
         "switch.reward=outcome: charge of a failure played with learning off");
  v.real("switch.baseline", p.baseline, {.def = 0.995, .lo = 0, .hi = 0.999999, .lo_open = true},
         "switch.input=change: lambda of the slow baseline filter");
  v.real("switch.change_range", s.change_range, {.def = 1, .lo = 0, .hi = 1e6, .lo_open = true},
         "switch.input=change: HLP inputs range over [-r, r]");
}

// The HLP's learning and its calibration on the LLP.
template <class V>
void describe_switch_learning(V& v, Parameters& x) {
  auto& s = x.switch_;
  auto& learning = s.params.learning;
  auto& calibration = x.experiment.switch_.calibration;
  v.real("switch.gamma", learning.gamma, {.def = 0.9, .lo = 0, .hi = 1, .territory = 0.995},
         "HLP discount (paper: 1; territory 0.995)");
  v.real("switch.alpha", learning.alpha, {.def = 0.1, .lo = 0, .hi = 10, .territory = 1},
         "HLP critic rate (territory, paper: 1.0)");
  v.real("switch.beta", learning.beta, {.def = 0.3, .lo = 0, .hi = 10, .territory = 0.5},
         "HLP actor rate (0.05 at first; territory, paper: 0.5)");
  v.real("switch.sigma", s.params.sigma, {.def = 0.5, .lo = 0, .hi = 100}, "HLP exploration noise of the paper rule (paper)");
  v.real("switch.weight_clip", s.weight_clip, {.def = 5, .lo = 0, .hi = 1e6},
         "HLP actor weights clipped to [-c, c]; 0 = no clip");
  v.flag("switch.calibrate", calibration.calibrate, {.def = true},
         "set the HLP input ranges and a, d from greedy episodes of the LLP");
  v.integer("switch.calibration_episodes", s.calibration_episodes, {.def = 300, .lo = 2, .hi = 1e7},
            "greedy episodes played to calibrate");
  v.real("switch.calibration_sigma_range", calibration.sigma_range, {.def = 10, .lo = 0, .hi = 1e6, .lo_open = true},
         "calibrated sigma_max = this x median TD std");
  v.real("switch.calibration_mu_range", calibration.mu_range, {.def = 2, .lo = 0, .hi = 1e6, .lo_open = true},
         "calibrated mu_range = this x median TD std");
  v.real("switch.calibration_a", calibration.a, {.def = 1, .lo = 0, .hi = 1e6, .lo_open = true},
         "calibrated a = this x median TD std");
  v.real("switch.calibration_d", calibration.d, {.def = 3, .lo = 0, .hi = 1e6, .lo_open = true},
         "calibrated d = this x median TD std");
}

// Experiments (docs/design.md 5): pretraining and switch training.
template <class V>
void describe_training(V& v, Parameters& x) {
  auto& pre = x.experiment.pretrain;
  auto& st = x.experiment.switch_train;
  auto& val = st.validation;
  v.integer("pretrain.episodes", x.episodes.pretrain, {.def = 50000, .lo = 1, .hi = 1e9}, "pretrain episodes (paper)");
  v.integer("pretrain.eval_episodes", pre.eval_episodes, {.def = 200, .lo = 0, .hi = 1e9},
            "greedy evaluation episodes after pretraining");
  v.integer("pretrain.checkpoint_every", pre.checkpoint_every, {.def = 2500, .lo = 0, .hi = 1e9, .territory = 0},
            "validate the greedy policy every N episodes and keep the best; 0 = keep the last "
            "(territory: 0, self-play has no success to validate)");
  v.integer("pretrain.checkpoint_episodes", pre.checkpoint_episodes, {.def = 100, .lo = 1, .hi = 1e9},
            "greedy validation episodes per checkpoint");
  v.integer("switch_train.episodes", x.episodes.switch_train, {.def = 80000, .lo = 1, .hi = 1e9, .territory = 50000},
            "switch-train episodes (paper; territory 50000)");
  v.integer("switch_train.change_every", st.change_every, {.def = 200, .lo = 1, .hi = 1e9, .territory = 1000},
            "switch training's random schedule: episodes between changes (paper: 1000)");
  v.flag("switch_train.reset_llp", st.reset_llp, {.def = true, .territory = false},
         "reset the LLP to its pretrained weights at each change (territory: off, Fig. 7 "
         "compares the modes on one continuing run)");
  v.integer("switch_train.validate_every", val.every, {.def = 5000, .lo = 0, .hi = 1e9, .territory = 0},
            "deploy the frozen switch on a validation schedule every N episodes and keep the best; 0 = keep "
            "the last (of the best candidate) (territory: 0, its sides have no success to validate)");
  v.integer("switch_train.validation_episodes", val.episodes, {.def = 3000, .lo = 1, .hi = 1e9},
            "episodes of each validation run");
  v.integer("switch_train.validation_change_every", val.change_every, {.def = 250, .lo = 1, .hi = 1e9},
            "validation schedule: a change every N episodes");
  v.integer("switch_train.candidates", st.candidates, {.def = 3, .lo = 1, .hi = 100, .territory = 1},
            "switches trained from independent streams; the best validated checkpoint of all is kept "
            "(territory: 1)");
  v.flag("switch_train.validation_screen", val.screen, {.def = true, .territory = false},
         "validation changes screened against the LLP: alternately ones that break it (greedy success "
         "< 0.95) and ones that do not (territory: off)");
  v.integer("switch_train.screen_episodes", val.screen_episodes, {.def = 20, .lo = 1, .hi = 1e6},
            "greedy episodes that screen one validation change");
  v.real("switch_train.validation_learning_cost", val.learning_cost, {.def = 0.1, .lo = 0, .hi = 1e6},
         "validation score = success - this x fraction of episodes with learning on (+ the reaction term)");
  v.real("switch_train.validation_reaction_weight", val.reaction_weight, {.def = 0.1, .lo = 0, .hi = 1e6},
         "validation score + this x the share of screened breaking changes reacted to within 20 episodes");
}

// Deployment, and the budgets of prerequisites a run trains on the way.
template <class V>
void describe_deploy(V& v, Parameters& x) {
  v.integer("deploy.episodes", x.episodes.deploy, {.def = 2000, .lo = 1, .hi = 1e9, .territory = 2500},
            "deploy episodes (hallway: paper; territory: the shifts schedule)");
  v.flag("deploy.deadline_qos", x.deploy.deadline_qos, {.def = false},
         "real time: the DDS deadline QoS (= the period) on AgentObservation and AgentCommand; off, Cyclone "
         "keeps no deadline timers (about 70 us less per 100 Hz round trip) and the plant still counts its "
         "deadline misses");
  v.choice("deploy.plant_delivery", x.deploy.plant_delivery, {.def = "listener", .names = {"listener", "waitset"}},
           "lockstep: the plant plays each step on Cyclone's receive thread as the last command arrives "
           "(listener: one thread hand-off less per exchange), or on its own thread woken by a waitset; "
           "real time always uses the waitset (the plant sleeps to its tick)");
  v.integer("auto.pretrain_episodes", x.experiment.auto_pretrain_episodes, {.def = 50000, .lo = 1, .hi = 1e9},
            "budget for pretraining an LLP a run needs when no --llp is given");
  v.integer("auto.switch_train_episodes", x.experiment.auto_switch_train_episodes,
            {.def = 80000, .lo = 1, .hi = 1e9, .territory = 50000},
            "budget for training an HLP a deploy run needs when no --hlp is given");
}

// The one description, in the order of `tdswitch config`.
template <class V>
void describe(V& v, Parameters& x) {
  v.integer("seed", x.experiment.seed, {.def = 1, .lo = 0, .hi = 9.0e18}, "run seed: every generator is derived from it");
  describe_hallway(v, x);
  describe_llp(v, x);
  describe_territory(v, x);
  describe_env(v, x);
  describe_switch_modes(v, x);
  describe_switch_detectors(v, x);
  describe_switch_hlp(v, x);
  describe_switch_outcome(v, x);
  describe_switch_learning(v, x);
  describe_training(v, x);
  describe_deploy(v, x);
}

}  // namespace

std::vector<KeySpec> parameter_schema() {
  SchemaBuilder builder;
  Parameters unused;  // the builder takes the keys, not the fields
  describe(builder, unused);
  return builder.take();
}

Parameters read_parameters(const Config& config) {
  ConfigReader reader(config);
  Parameters values;
  describe(reader, values);
  return values;
}

}  // namespace tdswitch::assembly
