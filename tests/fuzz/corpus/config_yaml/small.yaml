seed: 7
llp:
  alpha: 0.3
  gamma: 0.99
