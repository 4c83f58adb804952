# tdswitch-monitor against a real-time territory launch: hz on the observation topic reports
# 10 +- 0.5 Hz; record writes the samples of two topics to one CSV (header = the union of their
# fields); Ctrl-C ends a watch with exit 0. The launch is stopped with SIGTERM at the end.
source "$(dirname "$0")/monitor_common.sh"
pretrain territory
launch_realtime territory ter 3

timeout --foreground --preserve-status -s INT 9 "$MON" --run "$RUN" --timeout 10 hz AgentObservation > "$T/hz.out" || fail "hz failed (or not 0 on Ctrl-C)"
cat "$T/hz.out"
r=$(median_rate "$T/hz.out") || fail "territory: too few hz windows"
python3 -c "import sys; r=float('$r'); sys.exit(0 if 9.5 <= r <= 10.5 else 1)" || fail "territory: $r Hz, not 10 +- 0.5"
echo "OK: territory $r Hz"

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
