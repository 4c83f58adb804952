#pragma once
// The interface every game implements: the plant's view of a differential game. Observations are
// agent-major (agent a's inputs at [a * observation_size(), ...)).
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "facl/random.hpp"
#include "plant/environment.hpp"

namespace tdswitch::plant {

// kFailure: a game from outside (a user's game) ended the episode without every agent's success.
enum class Outcome { kRunning, kSuccess, kAlone, kTimeout, kInvaderWin, kDefenderWin, kFailure };

std::string_view outcome_name(Outcome o);

struct StepResult {
  Outcome outcome = Outcome::kRunning;  // kRunning while the episode goes on
  bool terminal = false;  // the critic does not bootstrap (V_t+1 = 0); false on a timeout
  bool over() const { return outcome != Outcome::kRunning; }
};

class Game {
 public:
  virtual ~Game() = default;
  virtual const std::vector<std::string>& agent_names() const = 0;
  virtual int observation_size() const = 0;
  virtual int max_steps() const = 0;
  // The environment parameters this game reads, with their allowed ranges, in CSV order.
  virtual std::vector<ParameterRange> environment_ranges() const = 0;

  // Start an episode in `env`; draws the start from `rng`; writes the first observations.
  virtual void reset(const Environment& env, facl::Rng& rng, std::span<double> observations) = 0;
  // Apply one action per agent; writes the next observations and each agent's reward.
  virtual StepResult step(std::span<const double> actions, std::span<double> observations,
                          std::span<double> rewards) = 0;
  // Whether `agent` counts this finished episode as a success.
  virtual bool succeeded(int agent, Outcome outcome) const = 0;

  int agent_count() const { return static_cast<int>(agent_names().size()); }
};

}  // namespace tdswitch::plant
