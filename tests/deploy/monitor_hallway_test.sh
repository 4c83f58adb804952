# tdswitch-monitor against a real-time hallway launch (switch.scope=agent: 2 controllers, 2
# switches, the plant, the launcher): list shows every participant with its real pid and the matches; echo
# --json prints valid JSON lines; a late joiner gets the transient-local history at once; hz on
# the observation topic reports 100 +- 5 Hz (per tick, and per agent; less the periods cyclictest saw the
# machine lose meanwhile); an unknown topic and no
# visible run are errors; a watch that outlives the run says so and exits 0.
source "$(dirname "$0")/monitor_common.sh"
pretrain hallway
launch_realtime hallway hw 20 hallway.horizon=2 switch.scope=agent  # up to 40 s: the hz runs with cyclictest take about 15 s

# No run visible (another domain): an error after the timeout, exit 1.
set +e
timeout 10 "$MON" --domain 77 --timeout 1 hz AgentObservation > "$T/none.out" 2>&1; rc=$?
set -e
[ "$rc" -eq 1 ] && grep -q "no tdswitch run visible in domain 77 after 1.0 s" "$T/none.out" || { cat "$T/none.out"; fail "no run: rc $rc"; }

# Unknown topic: exit 2, the known topics listed.
set +e
timeout 10 "$MON" --run "$RUN" echo NoSuchTopic > "$T/unknown.out" 2>&1; rc=$?
set -e
[ "$rc" -eq 2 ] && grep -q "unknown topic 'NoSuchTopic' (known: EpisodeStart, AgentObservation, AgentCommand" "$T/unknown.out" \
  || { cat "$T/unknown.out"; fail "unknown topic: rc $rc"; }

# list: all 2N+2 = 6 participants (the launcher, the plant, 2 controllers, 2 switches) with their real pids.
for i in $(seq 50); do [ -f "$OUT/logs/pids.txt" ] && [ "$(wc -l < "$OUT/logs/pids.txt")" -eq 6 ] && break; sleep 0.2; done
timeout 20 "$MON" --run "$RUN" --timeout 10 list > "$T/list.out" || { cat "$T/list.out"; fail "list failed"; }
cat "$T/list.out"
grep -q "participants (6):" "$T/list.out" || fail "list: not 6 participants (2N+2)"
while read -r role pid; do
  grep -Eq "^ +$role +tdswitch-[a-z]+ +pid $pid +host " "$T/list.out" || fail "list: no $role with pid $pid"
done < "$OUT/logs/pids.txt"
grep -Eq "writer plant +-> controller/diana, controller/sharon$" "$T/list.out" || fail "list: observation writer matches"
grep -q "tdswitch_EpisodeReport  type tdswitch::msg::EpisodeReport  reliable transient-local keep-last 64" "$T/list.out" \
  || fail "list: EpisodeReport type and QoS"

# echo --count 5 --json: five valid JSON lines of this run with the observation fields.
timeout 20 "$MON" --run "$RUN" echo AgentObservation --count 5 --json > "$T/echo.out" || fail "echo failed"
python3 - "$T/echo.out" "$RUN" <<'PY'
import json, sys
lines = open(sys.argv[1]).read().splitlines()
assert len(lines) == 5, "%d lines" % len(lines)
for l in lines:
    s = json.loads(l)
    for k in ("topic", "source_time", "agent", "run", "episode", "step", "status", "observation", "reward"):
        assert k in s, "missing " + k
    assert s["topic"] == "AgentObservation" and s["run"] == sys.argv[2] and s["agent"] in ("diana", "sharon"), s
    assert len(s["observation"]) == 4 and s["episode"] >= 1, s
print("OK: echo --json", lines[0][:100])
PY

# A late joiner: the episode results played so far arrive at once (transient-local).
start=$(date +%s%N)
timeout 10 "$MON" --run "$RUN" echo EpisodeResult --agent diana --count 1 > "$T/late.out" || fail "late echo failed"
ms=$(( ($(date +%s%N) - start) / 1000000 ))
grep -Eq "^EpisodeResult agent=diana run=$RUN episode=1 outcome=[a-z_]+ success=(true|false) success_ratio=" "$T/late.out" \
  || { cat "$T/late.out"; fail "late joiner: not episode 1 first"; }
echo "OK: late joiner got episode 1 in $ms ms"

# hz: 100 +- 5 Hz per tick, and for one agent, less what the machine lost meanwhile.
measure_hz "$T/hz.out" 6 100 --run "$RUN" hz AgentObservation
measure_hz "$T/hz1.out" 5 100 --run "$RUN" hz AgentObservation --agent sharon
cat "$T/hz.out" "$T/hz1.out"
for f in hz hz1; do
  rate_ok "$T/$f.out" 100 5 || fail "$f: not 100 +- 5 Hz beyond what the machine explains"
done

# A watch that outlives the run: says the run ended, exit 0.
timeout 60 "$MON" --run "$RUN" echo EpisodeStart > "$T/tail.out" 2> "$T/tail.err" &
tail_pid=$!
STARTED+=($tail_pid)
wait "$LAUNCH" || { tail -n 5 "$OUT"/logs/*.log; fail "the launch failed with the monitor watching"; }
wait "$tail_pid" || { cat "$T/tail.err"; fail "echo did not exit 0 at the end of the run"; }
grep -q "run $RUN ended" "$T/tail.err" || { cat "$T/tail.err"; fail "no 'ended' message"; }
[ "$(($(wc -l < "$OUT/episodes.csv")))" -ge 10 ] || fail "episodes.csv incomplete"
echo "OK: monitor hallway"
