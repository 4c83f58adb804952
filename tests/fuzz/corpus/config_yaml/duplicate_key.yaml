llp:
  alpha: 0.3
  alpha: 0.4
