# A baseline switch deciding in real time (issue 37): `tdswitch-launch hallway-deploy --pace realtime`
# with switch.mode=$1 on a schedule with one drastic change ($2) at episode 4 of 6:
#   heavy  mass 3 kg, friction 0.5: no agent can reach the hallway's end within the horizon, so every
#          episode after the change fails (what success-threshold watches);
#   light  mass 0.1 kg, friction 0.5: the episodes still succeed, but the LLP's critic mispredicts
#          them, its TD std 14-18 times the nominal median (what the change detectors watch).
# Checks: the launch ends with no error and every node complete; episodes.csv has no learning
# episode before the change and at least one after it; each of its decisions is the one the switch
# node published (SwitchDecision, seen by tdswitch-monitor), and the switch's LoopStats counted them.
# Timing is not judged (the loop_timing tests judge it against cyclictest). A failed real-time
# attempt (a VM stall can end one) is printed and tried once more.
#
# The fixture, an LLP that succeeds nominally: pretrained in-process at the default budget (50,000
# episodes, about 10 s here) on a short hallway (6 m, starts within 1 m, a 4 s horizon). Its greedy
# nominal episodes take about 3 s and succeed (200 of 200 for pretraining seeds 2 and 3, 199 of 200
# for seed 1); a 3 kg plant at friction 0.5 covers at most 4.3 m in 4 s, short of the 5 m needed.
# The detectors calibrate on this nominal environment (switch.calibration_episodes, in the switch
# node), which is also the schedule's first segment.
source "$(dirname "$0")/common.sh"
mode=${1:?a switch.mode}
change=${2:?heavy or light}
case "$change" in
  heavy) mass=3 ;;
  light) mass=0.1 ;;
  *) fail "change: heavy or light, not '$change'" ;;
esac
episodes=6
geometry=(--set hallway.length=6 --set hallway.start_max=1 --set hallway.horizon=4)
schedule=(--set env.schedule=random --set env.change_every=3 --set env.mass_min="$mass" --set env.mass_max="$mass"
          --set env.friction_min=0.5 --set env.friction_max=0.5)

t0=$(date +%s)
timeout 120 "$TDSWITCH_BIN/tdswitch" run hallway-pretrain --out "$T/pre" --episodes 50000 --seed 1 "${geometry[@]}" --quiet \
  || fail "pretraining the fixture's LLP failed"
LLP="$T/pre/policies/llp.tdp"
echo "fixture: LLP pretrained in $(( $(date +%s) - t0 )) s"
run_args=(--episodes "$episodes" --seed 7 --llp "$LLP" "${geometry[@]}" "${schedule[@]}" --quiet)

# The fixture itself, in-process with learning off: nominal episodes succeed, and the change does what
# $change promises. A failure here is the fixture's, not the switch's.
timeout 60 "$TDSWITCH_BIN/tdswitch" run hallway-deploy --out "$T/greedy" --set switch.mode=off "${run_args[@]}" \
  || fail "the fixture's in-process run failed"
/usr/bin/python3 - "$T/greedy/episodes.csv" "$change" <<'PY' || fail "the fixture gives no clean pattern (in-process, learning off)"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
first = (rows[0]["mass"], rows[0]["friction"])
before = [r for r in rows if (r["mass"], r["friction"]) == first]
after = [r for r in rows if (r["mass"], r["friction"]) != first]
assert before and after, "no change in the schedule"
failed = [r["episode"] for r in before if r["success"] != "1"]
assert not failed, f"nominal episodes failed: {failed}"
if sys.argv[2] == "heavy":
    assert all(r["success"] == "0" for r in after), "an episode after the change succeeded"
else:
    low, high = min(float(r["td_std"]) for r in after), max(float(r["td_std"]) for r in before)
    assert low > 3 * high, f"TD std after the change (min {low}) is not above 3x the nominal one (max {high})"
PY

# One real-time launch, watched: the decisions on the wire and the switch's LoopStats.
realtime_attempt() {
  local out=$1 run=$2 watchers=() p rc=0
  timeout 120 "$TDSWITCH_BIN/tdswitch-monitor" --run "$run" --timeout 60 echo SwitchDecision --json \
    > "$T/$out.decisions.jsonl" 2> "$T/$out.decisions.err" &
  watchers+=($!)
  timeout 120 "$TDSWITCH_BIN/tdswitch-monitor" --run "$run" --timeout 60 echo LoopStats --json \
    > "$T/$out.stats.jsonl" 2> "$T/$out.stats.err" &
  watchers+=($!)
  STARTED+=("${watchers[@]}")
  timeout 90 "$TDSWITCH_BIN/tdswitch-launch" hallway-deploy --out "$T/$out" --run "$run" --pace realtime \
    --set switch.mode="$mode" "${run_args[@]}" || rc=$?
  # A monitor ends once the run's plant has left; at most 10 s more, then it is stopped.
  for _ in $(seq 100); do
    kill -0 "${watchers[0]}" 2>/dev/null || kill -0 "${watchers[1]}" 2>/dev/null || break
    sleep 0.1
  done
  for p in "${watchers[@]}"; do kill -TERM "$p" 2>/dev/null || true; wait "$p" || true; done
  return "$rc"
}
for attempt in 1 2; do
  out="rt$attempt"
  t0=$(date +%s)
  realtime_attempt "$out" "$RUN_PREFIX-rt$attempt" && break
  echo "real-time attempt $attempt failed:" >&2
  tail -n 5 "$T/$out"/logs/*.log >&2 || true
  [ "$attempt" -lt 2 ] || fail "the real-time launch failed in both attempts (switch.mode=$mode, change $change)"
done
echo "real time: launch of $episodes episodes in $(( $(date +%s) - t0 )) s"

/usr/bin/python3 - "$T/$out" "$T/$out.decisions.jsonl" "$T/$out.stats.jsonl" "$mode" "$change" <<'PY' \
  || { tail -n 5 "$T/$out"/logs/*.log >&2; fail "the real-time run of switch.mode=$mode ($change change) is wrong, above"; }
import csv, json, math, sys
out, decisions_file, stats_file, mode, change = sys.argv[1:]
def fail(msg):
    print("FAIL:", msg, file=sys.stderr)
    sys.exit(1)

s = json.load(open(out + "/summary.json"))
if "error" in s:
    fail(f"the run's summary holds an error: {s['error']}")
if "switch/team" not in s["nodes"]:
    fail(f"no switch node in the summary: {sorted(s['nodes'])}")
for role, n in s["nodes"].items():
    if n.get("status") != "complete" or "error" in n:
        fail(f"{role}: status {n.get('status')}, error {n.get('error')}")

rows = list(csv.DictReader(open(out + "/episodes.csv")))
episodes = max(int(r["episode"]) for r in rows)
first = (rows[0]["mass"], rows[0]["friction"])
changed = [int(r["episode"]) for r in rows if (r["mass"], r["friction"]) != first]
if not changed:
    fail("no change of the environment in episodes.csv")
c = min(changed)
learning = sorted({int(r["episode"]) for r in rows if r["learning_on"] == "1"})
pattern = "".join("1" if e in learning else "0" for e in range(1, episodes + 1))
if any(e < c for e in learning):
    fail(f"learning before the first change (episode {c}): learning episodes {learning}, per episode {pattern}")
if not any(e >= c for e in learning):
    fail(f"no learning episode after the change at episode {c}: per episode {pattern}")

# Every decision in episodes.csv is the one the switch node published for that agent and episode.
published = {}
for line in open(decisions_file):
    if line.startswith("{"):
        d = json.loads(line)
        published[(d["agent"], d["episode"])] = d
for r in rows:
    key = (r["agent"], int(r["episode"]))
    d = published.get(key)
    if d is None:
        fail(f"no SwitchDecision seen for agent {key[0]}, episode {key[1]} (the monitor saw {len(published)})")
    if d["learning_on"] != (r["learning_on"] == "1") or not math.isclose(
            d["hlp_output"], float(r["hlp_output"]), rel_tol=1e-8, abs_tol=1e-12):  # the CSV's 9 digits
        fail(f"episodes.csv's decision for {key} (learning_on {r['learning_on']}, output {r['hlp_output']}) is not "
             f"the switch node's ({d['learning_on']}, {d['hlp_output']})")
counted = 0
for line in open(stats_file):
    if line.startswith("{"):
        st = json.loads(line)
        if st["participant"] == "switch/team":
            counted = max(counted, st["iterations"])
# The decision after episode N-1 is counted while episode N plays (about 3 s; LoopStats: every 1 s).
if counted < episodes - 1:
    fail(f"the switch node's LoopStats counted {counted} decisions; at least {episodes - 1} expected")
print(f"OK: real time, switch.mode={mode}, {change} change at episode {c}: learning per episode {pattern} "
      f"(each of the {len(rows)} rows the decision switch/team published; its LoopStats counted {counted}; "
      f"{s['realtime']['deadline_misses']} deadline misses, not judged)")
PY
