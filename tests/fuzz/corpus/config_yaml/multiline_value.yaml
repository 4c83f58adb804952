switch:
  mode: |
    learned
    off
