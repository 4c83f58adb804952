#!/usr/bin/env bash
# Real-time check (issue 5, "Real time"; not a ctest test: 2 minutes on an idle machine):
# a 60 s hallway run at 0.01 s and a 60 s territory run at 0.1 s, both --pace realtime; prints the
# deadline misses and the loop lateness (median, p99, max) from summary.json. The runs are capped at
# 60 s (episodes x horizon); an episode that ends early makes a run shorter: the ticks are printed.
# Usage: bench/realtime_check.sh [BUILD_DIR]
set -euo pipefail
BUILD=${1:-$(dirname "$0")/../build}
BIN=$(cd "$BUILD/bin" && pwd)
T=$(mktemp -d /tmp/tdswitch-rt.XXXXXX)
trap 'rm -rf "$T"' EXIT
unset CYCLONEDDS_URI
status=0
check() {  # game episodes horizon
  local game=$1 episodes=$2 horizon=$3
  "$BIN/tdswitch" run "$game-pretrain" --out "$T/pre-$game" --episodes 300 --quiet
  "$BIN/tdswitch" run "$game-switch-train" --out "$T/st-$game" --episodes 100 --llp "$T/pre-$game/policies/llp.tdp" \
    --set switch_train.validate_every=0 --quiet
  timeout 200 "$BIN/tdswitch-launch" "$game-deploy" --out "$T/$game" --pace realtime --run "rt$$-$game" \
    --episodes "$episodes" --set "$game.horizon=$horizon" --quiet \
    --llp "$T/pre-$game/policies/llp.tdp" --hlp "$T/st-$game/policies/hlp.tdp"
  python3 - "$T/$game/summary.json" "$game" <<'PY' || status=1
import json, sys
s = json.load(open(sys.argv[1])); r = s["realtime"]
print("%-9s period %.2f s, %d ticks in %.1f s: deadline misses %d, missed periods %d, lateness median %.0f us, p99 %.0f us, max %.0f us"
      % (sys.argv[2], r["period_s"], r["ticks"], s["wall_time_s"], r["deadline_misses"], r["missed_periods"],
         r["lateness_median_us"], r["lateness_p99_us"], r["lateness_max_us"]))
sys.exit(1 if r["deadline_misses"] else 0)
PY
}
check hallway 10 6
check territory 1 60
exit $status
