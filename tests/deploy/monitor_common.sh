# Shared by the tdswitch-monitor tests: common.sh, a small pretrained LLP (threshold switch: no HLP
# needed) and the monitor binary. Each monitor started in the background goes into STARTED.
source "$(dirname "$0")/common.sh"
MON="$TDSWITCH_BIN/tdswitch-monitor"
[ -x "$MON" ] || fail "no tdswitch-monitor in $TDSWITCH_BIN"
pretrain() {  # $1: game -> $LLP
  timeout 60 "$TDSWITCH_BIN/tdswitch" run "$1-pretrain" --out "$T/pre-$1" --episodes 300 --quiet
  LLP="$T/pre-$1/policies/llp.tdp"
}
# Starts a realtime launch in the background: $1 game, $2 run suffix, $3 episodes, more: --set k=v.
launch_realtime() {
  local game=$1 name=$2 episodes=$3
  shift 3
  RUN="$RUN_PREFIX-$name"
  OUT="$T/$name"
  timeout 90 "$TDSWITCH_BIN/tdswitch-launch" "$game-deploy" --out "$OUT" --pace realtime --run "$RUN" \
    --episodes "$episodes" --llp "$LLP" --set switch.mode=threshold "$@" --quiet > "$T/$name.launch.log" 2>&1 &
  LAUNCH=$!
  STARTED+=($LAUNCH)
}
# The median "average rate" of hz output file $1 (at least 3 windows): one stall of a loaded host
# lowers one window's rate; a wrong rate computation moves them all.
median_rate() {
  python3 - "$1" <<'PY'
import re, statistics, sys
rates = [float(m) for m in re.findall(r"average rate: ([0-9.]+) Hz", open(sys.argv[1]).read())]
if len(rates) < 3:
    sys.exit(f"{sys.argv[1]}: {len(rates)} hz windows, want at least 3")
print(statistics.median(rates))
PY
}
# hz judged against the machine (issue 23): `measure_hz OUT SECONDS NOMINAL_HZ hz-args...` runs
# `tdswitch-monitor hz` for SECONDS with cyclictest on the deployment's CPU at the loop's period
# alongside, then `rate_ok OUT NOMINAL_HZ TOLERANCE_HZ` checks the median window rate: within the
# tolerance of the nominal rate, less the periods the machine itself lost meanwhile (a wake-up of
# cyclictest L late: L / period periods in which no loop on that CPU could tick).
measure_hz() {
  local out=$1 seconds=$2 nominal=$3 rc
  shift 3
  local cpu period_us
  cpu=$(python3 -c "import os; print(sorted(os.sched_getaffinity(0))[-1])")
  period_us=$(python3 -c "print(round(1e6 / $nominal))")
  start_cyclictest "$cpu" "$period_us" 60 "$out.cyc"
  python3 -c "import time; print(time.monotonic_ns())" > "$out.t0"
  set +e; timeout --foreground --preserve-status -s INT "$seconds" "$MON" "$@" > "$out" 2>&1; rc=$?; set -e
  python3 -c "import time; print(time.monotonic_ns())" > "$out.t1"
  stop_cyclictest
  [ $rc -eq 0 ] || { cat "$out"; fail "hz failed: exit $rc"; }
}
rate_ok() {
  python3 - "$1" "$2" "$3" "$BASELINE_PY" <<'PY'
import re, statistics, sys
out, nominal, tol = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
sys.path.insert(0, sys.argv[4])
import machine_baseline
rates = [float(m) for m in re.findall(r"average rate: ([0-9.]+) Hz", open(out).read())]
if len(rates) < 3:
    sys.exit("%s: %d hz windows, want at least 3" % (out, len(rates)))
r = statistics.median(rates)
t0, t1 = int(open(out + ".t0").read()), int(open(out + ".t1").read())
base = machine_baseline.load(out + ".cyc.txt", out + ".cyc.json")
period = round(1e9 / nominal)
lost = base.lost_periods(t0, t1, period)
share = min(1.0, lost / max(1.0, (t1 - t0) / period))
low = nominal * (1 - share) - tol
print("%s: median %.2f Hz; machine (cyclictest, same CPU and period): %d wake-ups, p99 %.0f us, %d periods lost (%.1f %%); "
      "bounds %.2f-%.2f Hz" % (out.rsplit("/", 1)[-1], r, base.cycles, base.percentile_ns(0.99) / 1e3, lost, 100 * share, low, nominal + tol))
sys.exit(0 if low <= r <= nominal + tol else 1)
PY
}
