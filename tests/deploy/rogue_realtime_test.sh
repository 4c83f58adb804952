# The rogue publisher against a real-time launch (issue 13): a rogue participant attacks every topic
# while the plant ticks at the game's period. No node may exit, and every receiver counts what it
# refused under the right reason (deadline misses may happen and are not asserted: a flood costs CPU).
source "$(dirname "$0")/common.sh"
: "${ROGUE:?}"
make_policies hallway
run="$RUN_PREFIX-rogue-rt"
timeout 60 "$ROGUE" "$run" diana 40 0 rogue 0.01 > "$T/rogue.out" 2>&1 &  # hallway.dt: the run's deadline QoS
rogue=$!
STARTED+=($rogue)
# Every node's LoopStats carries its drops per reason: watched here as a user would.
timeout 60 "$TDSWITCH_BIN/tdswitch-monitor" --run "$run" --timeout 30 echo LoopStats --json > "$T/stats.jsonl" 2> "$T/monitor.err" &
monitor=$!
STARTED+=($monitor)
timeout 90 "$TDSWITCH_BIN/tdswitch-launch" hallway-deploy --out "$T/rt" --run "$run" --pace realtime \
  --episodes 3 --set hallway.horizon=1 --seed 5 --llp "$LLP" --hlp "$HLP" --quiet \
  || { tail -n 5 "$T"/rt/logs/*.log >&2; fail "tdswitch-launch failed: a node exited"; }
kill -TERM "$rogue" "$monitor" 2>/dev/null || true
wait "$rogue" || true
wait "$monitor" || true
cat "$T/rogue.out"
[ "$(rows "$T/rt/episodes.csv")" -eq 7 ] || fail "not every episode on disk"
python3 - "$T/rt/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
d = s["dds"]["dropped"]
print("plant:", d, "deadline misses:", s["realtime"]["deadline_misses"])
assert d["foreign_writer"] > 100 and "rogue" in d["foreign_writer_roles"], d  # its commands reach the plant
assert d["invalid"] == 0, "a foreign sample reached the plant's content checks"
for role, n in s["nodes"].items():
    print(role + ":", n["status"], n["dropped"])
    assert n["status"] == "complete", role
    assert n["dropped"]["foreign_writer"] > 0 and n["dropped"]["invalid"] == 0, role
PY
python3 - "$T/stats.jsonl" <<'PY'
import json, sys
last = {}
for line in open(sys.argv[1]):
    line = line.strip()
    if line.startswith("{"):
        s = json.loads(line)
        last[s["participant"]] = s["dropped"]
for role in ("plant", "controller/diana", "controller/sharon", "switch/team"):
    assert role in last, f"no LoopStats from {role}: {sorted(last)}"
    print("LoopStats", role + ":", last[role])
    assert last[role]["foreign_writer"] > 0, f"{role}'s LoopStats counts no foreign writer"
PY
echo "OK: real time, rogue samples refused and counted in every node (summary and LoopStats), no node exited"
