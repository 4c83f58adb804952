# The learning switch exactly as the paper writes it (docs/design.md 4): one switch per agent, the
# sign of the explored output decides, gamma 1, reward (18) with the hand-set scales, no filter,
# no calibration, switch training with a change every 1000 episodes and no LLP reset.
#   tdswitch run hallway-deploy --out out/paper --config configs/paper-switch.yaml
# It learns nothing useful (docs/results/hallway.md): on in 94-100 % of episodes.
switch:
  scope: agent
  rule: paper
  filter: 0
  gamma: 1
  alpha: 0.1
  beta: 0.05
  sigma: 0.5
  weight_clip: 0
  calibrate: false
  mu_range: 0.02
  sigma_max: 0.3
  a: 0.01
  d: 0.05
switch_train:
  change_every: 1000
  reset_llp: false
