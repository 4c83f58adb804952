# A participant that never starts: a clear error naming it within the start-up timeout.
source "$(dirname "$0")/common.sh"
make_policies hallway
run="$RUN_PREFIX-missing"
# Both controllers and the plant, no switch.
for a in diana sharon; do
  timeout 30 "$TDSWITCH_BIN/tdswitch-controller" hallway-deploy --agent $a --llp "$LLP" --out "$T/dds" --run "$run" \
    --startup-timeout 10 > "$T/$a.log" 2>&1 &
  STARTED+=($!)
done
start=$(date +%s%N)
set +e
timeout 30 "$TDSWITCH_BIN/tdswitch-plant" hallway-deploy --out "$T/dds" --run "$run" --startup-timeout 2 --quiet 2> "$T/plant.err"
rc=$?
set -e
ms=$(( ($(date +%s%N) - start) / 1000000 ))
cat "$T/plant.err"
[ "$rc" -eq 1 ] || fail "the plant exited $rc without its switch (a missing peer is a runtime failure: 1)"
grep -q "switch/team" "$T/plant.err" || fail "the error does not name switch/team"
grep -q "controller/" <<<"$(grep -o "no participant for [^(]*" "$T/plant.err")" && fail "names a present controller as missing"
[ "$ms" -lt 4500 ] || fail "took ${ms} ms with a 2 s start-up timeout"
echo "OK: missing switch/team named after ${ms} ms (timeout 2 s)"
