# tdswitch-monitor against a real-time territory launch: hz on the observation topic reports
# 10 +- 0.5 Hz; record writes the samples of two topics to one CSV (header = the union of their
# fields); Ctrl-C ends a watch with exit 0. The launch is stopped with SIGTERM at the end.
source "$(dirname "$0")/monitor_common.sh"
pretrain territory
launch_realtime territory ter 3

measure_hz "$T/hz.out" 9 10 --run "$RUN" --timeout 10 hz AgentObservation
cat "$T/hz.out"
rate_ok "$T/hz.out" 10 0.5 || fail "territory: not 10 +- 0.5 Hz beyond what the machine explains"
echo "OK: territory hz"

timeout 20 "$MON" --run "$RUN" record AgentObservation EpisodeStart --out "$T/rec.csv" --count 12 || fail "record failed"
python3 - "$T/rec.csv" "$RUN" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 12, len(rows)
topics = {r["topic"] for r in rows}
assert topics == {"AgentObservation", "EpisodeStart"}, topics  # the episode start is transient-local
for r in rows:
    assert r["run"] == sys.argv[2] and float(r["source_time"]) > 0, r
obs = [r for r in rows if r["topic"] == "AgentObservation"]
assert all(r["agent"] in ("invader", "defender") and len(r["observation"].split()) > 0 for r in obs), obs[0]
start = [r for r in rows if r["topic"] == "EpisodeStart"][0]
assert "v_invader=" in start["environment"] and start["agent"] == "", start
print("OK: record", len(rows), "rows, columns", list(rows[0].keys()))
PY
kill -TERM "$LAUNCH"
wait "$LAUNCH" || true
echo "OK: monitor territory"
