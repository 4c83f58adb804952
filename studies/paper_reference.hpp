#pragma once
// The values the paper reports for the hallway's switch (its Figs. 4-6), which `tdswitch reproduce`
// prints beside ours. They are facts about a published result, not parameters: a typed constant
// here, checked by the compiler, rather than a YAML file that `--set` could seem to tune.
#include <array>
#include <string_view>

namespace tdswitch::studies {

// A range of episodes the paper gives as "lo-hi".
struct EpisodeRange {
  int lo = 0, hi = 0;
};

// The general values, from the switch-training figures and the Fig. 6 text.
struct PaperSwitchValues {
  double td_std_spike;              // the one TD-std spike after a change (Fig. 5)
  double td_std_after_large_change;  // where the TD std settles after a large change (Fig. 6)
  EpisodeRange change_to_on;        // episodes from a change until the switch is on
  std::string_view failure_to_on;   // from the first failure until the switch is on
  EpisodeRange recovery_small;      // learning episodes to recover from a small change
  EpisodeRange recovery_large;      // and from a large one
};

inline constexpr PaperSwitchValues kPaperSwitch{
    .td_std_spike = 2.07,
    .td_std_after_large_change = 0.3,
    .change_to_on = {1, 14},
    .failure_to_on = "next episode",
    .recovery_small = {3, 5},
    .recovery_large = {134, 184},
};

// What the paper's Fig. 6 text says of each change of the `fig6` schedule, in schedule order.
struct PaperFig6Change {
  int change;  // 0-based index in the schedule
  std::string_view reaction;
};

inline constexpr std::array<PaperFig6Change, 3> kPaperFig6Changes{{
    {0, "on after 13 episodes (514); 3 learning episodes in all"},
    {1, "on the next episode; 184 episodes to adapt"},
    {2, "134 learning episodes in all, settled at 2034"},
}};

// The paper's text for change `change` of `fig6`, "-" for a change it does not describe.
constexpr std::string_view paper_fig6_reaction(int change) {
  for (const auto& c : kPaperFig6Changes)
    if (c.change == change) return c.reaction;
  return "-";
}

}  // namespace tdswitch::studies
