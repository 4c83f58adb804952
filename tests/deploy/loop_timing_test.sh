# Loop timing over DDS (issue 7; label "timing", run serially), judged against the machine measured
# in the same run (issue 23): cyclictest runs for the whole launch on the deployment's CPU at the
# loop's period (common.sh start_cyclictest; tests/deploy/machine_baseline.py says how the two
# align). $1 is what to check:
#   latency GAME EPISODES HORIZON MIN_TICKS: a real-time run of at least 20 s, every node pinned to
#     one CPU (tdswitch-launch's realtime default), nothing else watching. Only what the stack adds
#     counts: no miss that cyclictest's wake-ups do not explain (within one period, at least as
#     late), the plant -> controller -> plant round trip's median at most 0.9 ms above cyclictest's
#     median wake-up latency, and its p99 at most 2 ms + 3 x cyclictest's p99 (a round trip
#     is three wake-ups on this CPU: plant, controller, plant) or 10 % of the period above
#     cyclictest's p99, whichever is larger (at 10 Hz the round trip starts from an idle machine, a
#     cold path cyclictest does not take: p99 2-6.6 ms against cyclictest's 0.24-2.4 ms, with no
#     miss). A 1 ms sleep in the controller's answer fails the median bound (its round trip's
#     median then exceeds 1.3 ms).
#   loopstats GAME EPISODES HORIZON MIN_TICKS: the same kind of run with a watcher (loop_observer)
#     subscribed to the observations and the plant's LoopStats: the median period between the
#     observations it received within 0.5 ms of the published median, both within 0.5 ms of the
#     nominal period, and the iterations LoopStats counted between its first and last sample within
#     3 (+0.5 %) of the observations the watcher received in between. A separate run because the
#     watcher perturbs the latency: even on the other CPU, reading best effort, it raised the
#     round trip's median from about 0.35 to 0.7 ms. This run also sets deploy.deadline_qos=true, so
#     the DDS deadline QoS on the step path (off by default) keeps matching. Agreement, not speed:
#     cyclictest runs alongside only to print the machine's figures next to the loop's.
# An attempt that fails a bound is printed and the run tried again, up to three times; a LoopStats
# disagreement fails at once.
source "$(dirname "$0")/common.sh"
check=$1 game=$2 episodes=$3 horizon=$4 min_ticks=$5
case "$check" in latency|loopstats) ;; *) fail "usage: loop_timing_test.sh latency|loopstats GAME EPISODES HORIZON MIN_TICKS" ;; esac
agent=$([ "$game" = hallway ] && echo diana || echo defender)
make_policies "$game"
extra=()
[ "$check" = loopstats ] && extra=(--set deploy.deadline_qos=true)
watcher_cpu=$(python3 -c "import os; print(sorted(os.sched_getaffinity(0))[0])")
deploy_cpu=$(python3 -c "import os; print(sorted(os.sched_getaffinity(0))[-1])")  # the launch's realtime 'auto'
period_us=$([ "$game" = hallway ] && echo 10000 || echo 100000)  # hallway.dt, territory.dt
for attempt in 1 2 3; do
  run="$RUN_PREFIX-lt$attempt"
  out="$T/rt$attempt"
  start_cyclictest "$deploy_cpu" "$period_us" 150 "$T/cyc$attempt"
  timeout 120 "$TDSWITCH_BIN/tdswitch-launch" "$game-deploy" --out "$out" --pace realtime --run "$run" \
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
if check == "latency":
    assert len(r["misses"]) < 1024, "more misses than the plant keeps times of"
    machine, stack = machine_baseline.split_misses(s, base)
    over_median = r["round_trip_median_us"] - cyc_med
    p99_bound = max(2000 + 3 * cyc_p99, 100 * r["period_s"] * 1e3 + cyc_p99)
    print("  misses: %d the machine's, %d the stack's; round trip median %.0f us over the machine's (bound 900), p99 %.0f us (bound %.0f)"
          % (len(machine), len(stack), over_median, r["round_trip_p99_us"], p99_bound))
    for m in stack[:5]:
        print("  the stack's miss: %s at %.6f s, %.2f ms" % (m["kind"], m["at_ns"] / 1e9, m["span_ns"] / 1e6))
    sys.exit(0 if not stack and over_median <= 900 and r["round_trip_p99_us"] <= p99_bound else 3)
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
    echo "OK: $game real time, attempt $attempt: $([ "$check" = latency ] && echo "nothing the machine does not explain" || echo "LoopStats agrees with the watcher")"
    exit 0
  else
    rc=$?
    [ "$rc" -eq 3 ] || fail "a check failed (see above)"
    grep -h "deadline miss" "$out/logs/plant.log" || true
  fi
done
fail "misses of the stack's own, or a round trip beyond the machine's baseline, in all three attempts"
