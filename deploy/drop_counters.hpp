#pragma once
// Why a receiver dropped a sample, one counter per reason (docs/design.md 8.4, failure behaviour: a bad
// sample is dropped and counted, never applied). Every node keeps one and writes it into its
// summary ("dropped"). Plain counters: no DDS.
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace tdswitch::deploy {

struct DropCounters {
  std::uint64_t invalid = 0;         // NaN, infinite, out of range, td_std < 0, td_count > steps, bad status
  std::uint64_t wrong_run = 0;       // another run's id
  std::uint64_t stale = 0;           // an episode or step already done
  std::uint64_t future = 0;          // an episode or step the protocol has not reached yet (sent early)
  std::uint64_t duplicate = 0;       // a second sample for what was already taken
  std::uint64_t unknown_agent = 0;   // an agent the game does not have
  std::uint64_t foreign_writer = 0;  // not from the participant that holds the sender's role
  std::vector<std::string> foreign_roles;  // who those writers claimed to be (a few, each once)

  // What `dropped_stale` has always counted: wrong run, episode or step, a duplicate, an unknown agent.
  std::uint64_t stale_total() const { return wrong_run + stale + future + duplicate + unknown_agent; }
  std::uint64_t total() const { return stale_total() + invalid + foreign_writer; }
  void add_foreign_role(const std::string& role) {
    if (foreign_roles.size() < 8 && std::find(foreign_roles.begin(), foreign_roles.end(), role) == foreign_roles.end())
      foreign_roles.push_back(role);
  }
  nlohmann::json to_json() const {
    return {{"invalid", invalid},   {"wrong_run", wrong_run},         {"stale", stale},
            {"future", future},     {"duplicate", duplicate},         {"unknown_agent", unknown_agent},
            {"foreign_writer", foreign_writer}, {"foreign_writer_roles", foreign_roles}};
  }
};

}  // namespace tdswitch::deploy
