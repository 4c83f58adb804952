#!/usr/bin/env bash
# A 60 s real-time hallway run (0.01 s period) with the Fast DDS controller for sharon, beside the
# same run all on Cyclone, each with `cyclictest -q -m -i 10000 -a 1 -D 60` running at the same
# time as the machine's baseline (issue 25; a measurement, not a ctest test: 2.5 minutes a pair).
# (The issue's `-n` is gone from cyclictest 2.40: clock_nanosleep is its default.)
# Prints each run's deadline misses, missed periods, lateness and command round trip
# (summary.json "realtime") and cyclictest's latency on CPU 1 (where the launch pins the nodes).
# Usage: bench/mixed_realtime.sh [BUILD_DIR] [RUNS]
set -euo pipefail
BUILD=${1:-$(dirname "$0")/../build}
RUNS=${2:-1}
BIN=$(cd "$BUILD/bin" && pwd)
[ -x "$BIN/tdswitch-controller-fastdds" ] || { echo "no tdswitch-controller-fastdds in $BIN" >&2; exit 2; }
T=$(mktemp -d /tmp/tdswitch-mixed-rt.XXXXXX)
CT=()
cleanup() { for p in "${CT[@]:-}"; do [ -n "$p" ] && kill "$p" 2>/dev/null || true; done; rm -rf "$T"; }
trap cleanup EXIT
unset CYCLONEDDS_URI
"$BIN/tdswitch" run hallway-pretrain --out "$T/pre" --episodes 300 --quiet
"$BIN/tdswitch" run hallway-switch-train --out "$T/st" --episodes 100 --llp "$T/pre/policies/llp.tdp" \
  --set switch_train.validate_every=0 --quiet
one() {  # $1: label; the rest: extra launch flags
  local label=$1 i=$2
  shift 2
  cyclictest -q -m -i 10000 -a 1 -D 60 > "$T/ct-$label-$i.txt" 2>&1 &
  CT+=($!)
  local ct=$!
  timeout 200 "$BIN/tdswitch-launch" hallway-deploy --out "$T/$label-$i" --pace realtime --run "mrt$$-$label-$i" \
    --episodes 10 --set hallway.horizon=6 --quiet --llp "$T/pre/policies/llp.tdp" --hlp "$T/st/policies/hlp.tdp" "$@"
  timeout 70 tail --pid="$ct" -f /dev/null || true
  python3 - "$T/$label-$i/summary.json" "$label" "$T/ct-$label-$i.txt" <<'PY'
import json, re, sys
s = json.load(open(sys.argv[1])); r = s["realtime"]
ct = open(sys.argv[3]).read()
m = re.search(r"Min:\s*(\d+)\s+Act:\s*\d+\s+Avg:\s*(\d+)\s+Max:\s*(\d+)", ct)
cts = "cyclictest min %s avg %s max %s us" % m.groups() if m else "cyclictest: " + ct.strip()[-200:]
print("%-8s %d ticks in %.1f s: deadline misses %d, missed periods %d, lateness median %.0f us p99 %s max %.0f us, "
      "round trip median %.0f us max %.0f us | %s"
      % (sys.argv[2], r["ticks"], s["wall_time_s"], r["deadline_misses"], r["missed_periods"], r["lateness_median_us"],
         r.get("lateness_p99_us", "?"), r["lateness_max_us"], r["round_trip_median_us"], r["round_trip_max_us"], cts))
PY
}
for i in $(seq 1 "$RUNS"); do
  one mixed "$i" --controller-exe sharon=tdswitch-controller-fastdds
  one cyclone "$i"
done
