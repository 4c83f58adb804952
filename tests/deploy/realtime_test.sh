# Real time: a short hallway run at the game's 0.01 s (5 episodes of 2 s): zero deadline misses,
# lateness statistics in summary.json. This 2-vCPU VM has occasional 5-20 ms stalls of whole
# processes (measured: lateness max), so a run with misses is tried up to three times; every attempt is
# printed, and the test fails unless one attempt has zero misses.
source "$(dirname "$0")/common.sh"
make_policies hallway
for attempt in 1 2 3; do
  TDSWITCH_DEBUG_MISSES=1 timeout 60 "$TDSWITCH_BIN/tdswitch-launch" hallway-deploy --out "$T/rt$attempt" --pace realtime \
    --run "$RUN_PREFIX-rt$attempt" --episodes 5 --set hallway.horizon=2 --llp "$LLP" --hlp "$HLP" --quiet \
    || { tail -n 5 "$T"/rt$attempt/logs/*.log >&2; fail "tdswitch-launch failed"; }
  grep -h "deadline miss" "$T/rt$attempt/logs/plant.log" || true
  if python3 - "$T/rt$attempt/summary.json" "$attempt" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
r = s["realtime"]
print("attempt %s realtime:" % sys.argv[2], r, "wall", s["wall_time_s"])
assert r["ticks"] > 900, "too few ticks"
for k in ("lateness_median_us", "lateness_p99_us", "lateness_max_us"):
    assert k in r
sys.exit(0 if r["deadline_misses"] == 0 else 3)
PY
  then
    echo "OK: realtime run without deadline misses (attempt $attempt)"
    exit 0
  else
    rc=$?
    [ "$rc" -eq 3 ] || fail "bad summary.json"
  fi
done
fail "deadline misses in all three attempts"
