# The TD-only learned switch: the hallway default before the switch could see the outcome. Its state
# is the filtered TD mean and std (docs/design.md 4.2, "level"), its reward (18) with the calibrated a, d,
# no learning cost; everything else as the embedded defaults (team switch, Bernoulli rule, filter
# 0.5, gamma 0.9, 3 validated candidates; docs/switch.md).
#   tdswitch run hallway-switch-train --out out/st-td --llp LLP --config configs/td-switch.yaml
#   tdswitch run hallway-deploy --out out/td --llp LLP --hlp out/st-td/policies/hlp.tdp --config configs/td-switch.yaml
# It can collapse: it leaves learning off while the agent fails, or breaks an agent that was fine
# (docs/results/outcome-switch.md).
switch:
  input: level
  reward: td
  cost_on: 0
