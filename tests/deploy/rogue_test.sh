# Hostile samples against a live lockstep launch (issue 13), from two participants the test starts
# itself: a "rogue" one in the run's partition from the start, and, once the run is going, a second
# participant claiming the role controller/diana. Together they send, on every topic: NaN, inf and
# out-of-range values, absurd TD statistics, other runs, far episode and step numbers, unknown
# agents, plausible samples sent early (the next step's observation, the episode's report, the next
# episode's decision), the plant's EpisodeStart re-sent with the learning flags flipped, and
# commands with the right step numbers. The run must equal its in-process twin byte for byte (no
# sample was applied), no node may exit, and each receiver must count the drops under the right
# reason in summary.json (the plant's "dds"."dropped", the others' "nodes").
source "$(dirname "$0")/common.sh"
: "${ROGUE:?}"
make_policies hallway
run="$RUN_PREFIX-rogue"
args=(--episodes 12 --seed 5 --llp "$LLP" --hlp "$HLP" --quiet)
timeout 120 "$TDSWITCH_BIN/tdswitch" run hallway-deploy --out "$T/inproc" "${args[@]}"
timeout 60 "$ROGUE" "$run" diana 50 > "$T/rogue.out" 2>&1 &
rogue=$!
STARTED+=($rogue)
timeout 120 "$TDSWITCH_BIN/tdswitch-launch" hallway-deploy --out "$T/dds" --run "$run" "${args[@]}" &
launch=$!
STARTED+=($launch)
# The second claimant of controller/diana joins once the genuine controller has answered (the first
# participant to write for a role keeps it).
for _ in $(seq 300); do
  [ -f "$T/dds/episodes.csv" ] && [ "$(rows "$T/dds/episodes.csv")" -ge 3 ] && break
  kill -0 "$launch" 2>/dev/null || break
  sleep 0.05
done
timeout 60 "$ROGUE" "$run" diana 50 0 controller/diana > "$T/claimant.out" 2>&1 &
claimant=$!
STARTED+=($claimant)
wait "$launch" || { tail -n 5 "$T"/dds/logs/*.log >&2; fail "tdswitch-launch failed: a node exited"; }
kill -TERM "$rogue" "$claimant" 2>/dev/null || true
wait "$rogue" || true
wait "$claimant" || true
cat "$T/rogue.out" "$T/claimant.out"
cmp "$T/inproc/episodes.csv" "$T/dds/episodes.csv" || fail "a rogue sample was applied: episodes.csv differ"
# A flipped learning flag applied would change the LLP weights: the policy files equal the twin's.
for f in llp hlp; do cmp "$T/inproc/policies/$f.tdp" "$T/dds/policies/$f.tdp" || fail "policies/$f.tdp differs from the twin's"; done
python3 - "$T/dds/summary.json" "$(grep -c . "$T/claimant.out")" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
d = s["dds"]
print("plant:", d["dropped"])
assert d["dropped"]["foreign_writer"] > 0, "the plant counted no foreign writer"
assert d["dropped"]["unknown_agent"] > 0, "the plant counted no command of an unknown agent"
assert d["dropped"]["invalid"] == 0, "a foreign sample reached the plant's content checks"
roles = d["dropped"]["foreign_writer_roles"]
assert "rogue" in roles, roles
nodes = s["nodes"]
for role, n in nodes.items():
    print(role + ":", n["status"], n["dropped"])
    assert n["status"] == "complete", role
c = nodes["controller/diana"]["dropped"]
assert c["foreign_writer"] > 0, "diana's controller took the rogue's observations or starts"
assert "rogue" in c["foreign_writer_roles"]
assert nodes["controller/sharon"]["dropped"]["foreign_writer"] > 0, "sharon's controller took the rogue's starts"
sw = [n for r, n in nodes.items() if r.startswith("switch/")]
assert sw and all(n["dropped"]["foreign_writer"] > 0 for n in sw), "a switch took the rogue's reports"
# The claimant of controller/diana: its commands had the right numbers; the plant names it.
if "controller/diana (a second participant)" not in roles:
    print("note: the claimant joined too late to be seen (roles %s)" % roles)
PY
grep -q "controller/diana (a second participant)" "$T/dds/summary.json" \
  || fail "the second participant claiming controller/diana was not refused and named"
echo "OK: every rogue sample dropped under its reason, no node exited, run equal to its in-process twin"
