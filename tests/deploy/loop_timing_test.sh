# Loop timing over DDS (issue 7; label "timing", run serially), judged against the machine measured
# in the same run (issue 23): cyclictest runs for the whole launch on the deployment's CPU at the
# loop's period (common.sh start_cyclictest; tests/deploy/machine_baseline.py says how the two
# align). $1 is what to check:
#   latency GAME EPISODES HORIZON MIN_TICKS: a real-time run of at least 20 s, every node pinned to
#     one CPU (tdswitch-launch's realtime default), nothing else watching. Only what the stack adds
#     counts: no miss that cyclictest's wake-ups do not explain (within one period, at least as
#     late), the plant -> controller -> plant round trip's median at most 300 us (100 Hz) or 450 us
#     (10 Hz) above cyclictest's median wake-up latency, and its p99 at most 3 x cyclictest's p99
#     (a round trip is three wake-ups on this CPU: plant, controller, plant) + 1.5 ms (100 Hz) or
#     + 5 ms (10 Hz); BOUNDS below says from what.
#   latency-slow GAME EPISODES HORIZON MIN_TICKS: the same run with the controller's sends delayed
#     1 ms each (tests/deploy/slow_send_shim.c in LD_PRELOAD, for tdswitch-controller only: a slower
#     stack; this kernel has no netem): the latency check must fail (exit 3) on its median bound,
#     and this test passes only when it does. One attempt.
#   loopstats GAME EPISODES HORIZON MIN_TICKS: the same kind of run with a watcher (loop_observer)
#     subscribed to the observations and the plant's LoopStats: the median period between the
#     observations it received within 0.5 ms of the published median, both within 0.5 ms of the
#     nominal period, and the iterations LoopStats counted between its first and last sample within
#     3 (+0.5 %) of the observations the watcher received in between. A separate run because the
#     watcher perturbs the latency: even on the other CPU, reading best effort, it raised the
#     round trip's median from about 0.35 to 0.7 ms. This run also sets deploy.deadline_qos=true, so
#     the DDS deadline QoS on the step path (off by default) keeps matching. Agreement, not speed:
#     cyclictest runs alongside only to print the machine's figures next to the loop's.
# BOUNDS, from what this machine measured (24 Dec, the shared 2-vCPU VM with six other helpers
# compiling, so noisier than CI; the round trip's median over cyclictest's median, its p99 against
# cyclictest's p99):
#   hallway (100 Hz): median 74-87 us over cyclictest's (88-91 us), p99 0.8-1.0 ms (cyclictest's
#     4.2-7.8 ms). Bounds: median 300 us over, p99 3 x cyclictest's + 1.5 ms.
#   territory (10 Hz): median 204-254 us over (quiet: about 150 us; each round trip starts from
#     an idle machine, a cold path cyclictest does not take), p99 10-12.5 ms (cyclictest's 61-83
#     ms; quiet, 2-6.6 ms against 0.24-2.4 ms). Bounds: median 450 us over, p99 3 x cyclictest's + 5 ms.
#   A steady 0.5 ms more per round trip fails the median bound at either rate; the controller's
#   sends delayed 1 ms gave a median 1156 us over (deploy.loop_timing_slow_stack).
# The latency check must pass in two attempts of at most three (one attempt lost to the machine is
# forgiven, a steady regression is not); a LoopStats disagreement fails at once.
source "$(dirname "$0")/common.sh"
check=$1 game=$2 episodes=$3 horizon=$4 min_ticks=$5
case "$check" in latency|latency-slow|loopstats) ;; *) fail "usage: loop_timing_test.sh latency|latency-slow|loopstats GAME EPISODES HORIZON MIN_TICKS" ;; esac
preload=()
attempts=(1 2 3)
if [ "$check" = latency-slow ]; then
  [ -f "${SLOW_SEND_SHIM:-}" ] || fail "SLOW_SEND_SHIM (the slow_send_shim library) is not set"
  slow_us=${SLOW_SEND_US:-1000}  # SLOW_SEND_US=500 ctest -R slow_stack: a 0.5 ms slower stack fails too
  preload=(env "LD_PRELOAD=$SLOW_SEND_SHIM" SLOW_SEND_PROCESS=tdswitch-controller "SLOW_SEND_US=$slow_us")
  attempts=(1)
fi
passed=0
agent=$([ "$game" = hallway ] && echo diana || echo defender)
make_policies "$game"
extra=()
[ "$check" = loopstats ] && extra=(--set deploy.deadline_qos=true)
watcher_cpu=$(python3 -c "import os; print(sorted(os.sched_getaffinity(0))[0])")
deploy_cpu=$(python3 -c "import os; print(sorted(os.sched_getaffinity(0))[-1])")  # the launch's realtime 'auto'
period_us=$([ "$game" = hallway ] && echo 10000 || echo 100000)  # hallway.dt, territory.dt
for attempt in "${attempts[@]}"; do
  run="$RUN_PREFIX-lt$attempt"
  out="$T/rt$attempt"
  start_cyclictest "$deploy_cpu" "$period_us" 150 "$T/cyc$attempt"
  timeout 120 "${preload[@]}" "$TDSWITCH_BIN/tdswitch-launch" "$game-deploy" --out "$out" --pace realtime --run "$run" \
    --episodes "$episodes" --set "$game.horizon=$horizon" --llp "$LLP" --hlp "$HLP" --quiet "${extra[@]}" &
  STARTED+=($!)
  launch=$!
  echo '{}' > "$T/observer$attempt.json"
  if [ "$check" = loopstats ]; then
    # On another CPU than the deployment (pinned to the last one): on the same CPU it doubled the
    # territory's p99 round trip (4.2 ms against 1.5 ms).
    taskset -c "$watcher_cpu" "$OBSERVER" "$run" "$agent" 120 > "$T/observer$attempt.json" &  # ends on SIGTERM or after 120 s
    STARTED+=($!)
    observer=$!
  fi
  wait "$launch" || { tail -n 5 "$out"/logs/*.log >&2; fail "tdswitch-launch failed"; }
  stop_cyclictest
  if [ "$check" = loopstats ]; then
    kill -TERM "$observer" 2>/dev/null || true
    wait "$observer" || fail "loop_observer failed"
  fi
  if python3 - "$out/summary.json" "$T/observer$attempt.json" "$attempt" "$min_ticks" "$check" "$T/cyc$attempt" "$BASELINE_PY" <<'PY'
import json, sys
sys.path.insert(0, sys.argv[7])
import machine_baseline
s = json.load(open(sys.argv[1])); r = s["realtime"]
o = json.load(open(sys.argv[2])); attempt, min_ticks, check = sys.argv[3], int(sys.argv[4]), sys.argv[5]
base = machine_baseline.load(sys.argv[6] + ".txt", sys.argv[6] + ".json")
nominal_ms = r["period_s"] * 1e3
print("attempt %s: %d ticks in %.1f s, deadline misses %d, missed periods %d" % (attempt, r["ticks"], s["wall_time_s"], r["deadline_misses"], r["missed_periods"]))
print("  round trip median %.0f us, p99 %.0f us, max %.0f us; lateness median %.0f us, p99 %.0f us, max %.0f us"
      % (r["round_trip_median_us"], r["round_trip_p99_us"], r["round_trip_max_us"], r["lateness_median_us"], r["lateness_p99_us"], r["lateness_max_us"]))
cyc_med, cyc_p99 = base.percentile_ns(0.5) / 1e3, base.percentile_ns(0.99) / 1e3
print("  machine (cyclictest, same CPU, same period, same run): %d wake-ups, latency median %.0f us, p99 %.0f us, max %.0f us"
      % (base.cycles, cyc_med, cyc_p99, base.sorted[-1] / 1e3))
assert r["ticks"] >= min_ticks, "only %d ticks (want %d)" % (r["ticks"], min_ticks)
if check.startswith("latency"):
    assert len(r["misses"]) < 1024, "more misses than the plant keeps times of"
    machine, stack = machine_baseline.split_misses(s, base)
    over_median = r["round_trip_median_us"] - cyc_med
    median_bound = 300 if r["period_s"] < 0.05 else 450
    p99_bound = 3 * cyc_p99 + (1500 if r["period_s"] < 0.05 else 5000)
    median_ok, p99_ok = over_median <= median_bound, r["round_trip_p99_us"] <= p99_bound
    print("  misses: %d the machine's, %d the stack's; round trip median %.0f us over the machine's (bound %d%s), p99 %.0f us (bound %.0f%s)"
          % (len(machine), len(stack), over_median, median_bound, "" if median_ok else ": FAILED", r["round_trip_p99_us"], p99_bound,
             "" if p99_ok else ": FAILED"))
    for m in stack[:5]:
        print("  the stack's miss: %s at %.6f s, %.2f ms" % (m["kind"], m["at_ns"] / 1e9, m["span_ns"] / 1e6))
    if check == "latency-slow":  # exit 4: only the median bound passed, which a 1 ms slower stack must fail
        sys.exit(3 if not median_ok else 4)
    sys.exit(0 if not stack and median_ok and p99_ok else 3)
first, last, seen = o["loop_stats_first"], o["loop_stats_last"], o["observed"]
assert first and last, "no LoopStats from the plant"
counted = last["iterations"] - first["iterations"]
published_ms = last["period"]["median_ns"] / 1e6
observed_ms = seen["period"]["median_ns"] / 1e6
print("  LoopStats: period median %.3f ms, p99 %.3f ms, lateness p99 %.0f us; %d iterations between its first and last sample"
      % (published_ms, last["period"]["p99_ns"] / 1e6, last["lateness"]["p99_ns"] / 1e3, counted))
print("  watcher:   period median %.3f ms, mean %.3f ms over %d observations; %d between those samples"
      % (observed_ms, seen["period"]["mean_ns"] / 1e6, seen["count"], seen["between_loop_stats"]))
# A mismatch is a bug, not a stall: it fails at once (exit 1).
assert abs(published_ms - nominal_ms) < 0.5, "LoopStats period median %.3f ms, nominal %.3f" % (published_ms, nominal_ms)
assert abs(observed_ms - published_ms) < 0.5, "watcher saw %.3f ms, LoopStats says %.3f" % (observed_ms, published_ms)
assert abs(counted - seen["between_loop_stats"]) <= 3 + 0.005 * counted, "LoopStats counted %d iterations, the watcher saw %d" % (counted, seen["between_loop_stats"])
PY
  then
    [ "$check" != latency-slow ] || fail "the latency check passed with the controller's sends delayed $slow_us us: it cannot see a slower stack"
    [ "$check" = latency ] || { echo "OK: $game real time, attempt $attempt: LoopStats agrees with the watcher"; exit 0; }
    passed=$(( passed + 1 ))
    echo "attempt $attempt passed ($passed of the 2 needed)"
    if [ "$passed" -ge 2 ]; then
      echo "OK: $game real time, $passed of $attempt attempts: nothing the machine does not explain"
      exit 0
    fi
  else
    rc=$?
    if [ "$check" = latency-slow ]; then
      [ "$rc" -ne 4 ] || fail "with the controller's sends delayed $slow_us us the median bound still held: it cannot see a slower stack"
      [ "$rc" -eq 3 ] || fail "a check failed (see above)"
      echo "OK: with the controller's sends delayed $slow_us us ($game), the latency check fails on its median bound, as it must"
      exit 0
    fi
    [ "$rc" -eq 3 ] || fail "a check failed (see above)"
    grep -h "deadline miss" "$out/logs/plant.log" || true
  fi
done
[ "$check" = latency ] || fail "misses of the stack's own, or a round trip beyond the machine's baseline, in all attempts"
fail "misses of the stack's own, or a round trip beyond the machine's baseline: $passed passing attempt(s) of three, 2 needed"
