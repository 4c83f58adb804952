# Bad samples from a rogue publisher (NaN, inf, out of range, wrong run/episode/step): dropped,
# counted in summary.json, never applied (the run still equals its in-process twin).
source "$(dirname "$0")/common.sh"
: "${ROGUE:?}"
make_policies hallway
run="$RUN_PREFIX-rogue"
args=(--episodes 10 --seed 5 --llp "$LLP" --hlp "$HLP" --quiet)
timeout 120 "$TDSWITCH_BIN/tdswitch" run hallway-deploy --out "$T/inproc" "${args[@]}"
timeout 60 "$ROGUE" "$run" diana 50 > "$T/rogue.out" 2>&1 &
rogue=$!
STARTED+=($rogue)
timeout 120 "$TDSWITCH_BIN/tdswitch-launch" hallway-deploy --out "$T/dds" --run "$run" "${args[@]}" \
  || { tail -n 5 "$T"/dds/logs/*.log >&2; fail "tdswitch-launch failed"; }
kill -TERM "$rogue" 2>/dev/null || true
wait "$rogue" || true
cat "$T/rogue.out"
cmp "$T/inproc/episodes.csv" "$T/dds/episodes.csv" || fail "a rogue sample was applied: episodes.csv differ"
python3 - "$T/dds/summary.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))["dds"]
print("summary.json dds:", d)
assert d["dropped_invalid"] > 0, "no invalid sample counted"
assert d["dropped_stale"] > 0, "no stale sample counted"
PY
echo "OK: rogue samples dropped and counted, run equal to its in-process twin"
