lpp:
  alpha: 0.3
