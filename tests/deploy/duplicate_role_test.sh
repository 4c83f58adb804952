# A participant that claims a node's role before the run starts (issue 13): samples are bound to the
# first participant of a role, so the genuine node must refuse to run rather than share its role.
# The launch fails (exit 1), the role claimed twice is named, nothing is applied.
source "$(dirname "$0")/common.sh"
: "${ROGUE:?}"
make_policies hallway
run="$RUN_PREFIX-dup"
timeout 60 "$ROGUE" "$run" diana 40 0 controller/diana > "$T/claimant.out" 2>&1 &
STARTED+=($!)
# Discovered before the genuine controller starts: wait (at most 10 s) until the monitor lists it.
for _ in $(seq 20); do
  timeout 5 "$TDSWITCH_BIN/tdswitch-monitor" --run "$run" --timeout 0.5 list 2>/dev/null | grep -q "controller/diana" && break
  sleep 0.5
done
set +e
timeout 60 "$TDSWITCH_BIN/tdswitch-launch" hallway-deploy --out "$T/dds" --run "$run" --episodes 3 --seed 5 \
  --llp "$LLP" --hlp "$HLP" --startup-timeout 5 --quiet 2> "$T/launch.err"
rc=$?
set -e
cat "$T/launch.err"
[ "$rc" -eq 1 ] || fail "the launch exited $rc with a second controller/diana in the run (expected 1)"
# Named by the genuine controller, or by the plant if it sees the claim first (the launcher then
# stops the rest, the controller included, before it has looked).
grep -q "more than one participant claims controller/diana" "$T/dds/logs/controller-diana.log" "$T/dds/logs/plant.log" \
  || { tail -n 3 "$T"/dds/logs/*.log >&2; fail "neither the controller nor the plant names the role claimed twice"; }
grep -q '"status": "failed"' "$T/dds/run.json" || fail "run.json does not say failed"
echo "OK: a role claimed twice before the start is refused and named"
