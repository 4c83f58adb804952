# DDS Security (--secure DIR, tdswitch-certs DIR): a secure lockstep launch equals `tdswitch run`
# byte for byte while probes try the run: two without credentials, writing in the run's partition
# and in diana's (they may neither read nor write any topic: nothing read, nothing matched, and the
# plant counts no foreign sample); one with the monitor's identity (it reads, every writer is
# refused); two with controller-diana's identity (its SwitchDecision writer is refused, and so are
# its AgentCommand and EpisodeReport writers in sharon's partition, while in its own they are not).
source "$(dirname "$0")/common.sh"
: "${PROBE:?set PROBE to the secure_probe helper}"
make_policies hallway
timeout 30 "$TDSWITCH_BIN/tdswitch-certs" "$T/certs" >/dev/null || fail "tdswitch-certs failed"
for f in ca_cert.pem governance.p7s plant/cert.pem plant/key.pem plant/permissions.p7s controller-diana/permissions.p7s \
         switch-team/cert.pem launcher/cert.pem monitor/permissions.p7s; do
  [ -s "$T/certs/$f" ] || fail "tdswitch-certs made no $f"
done
openssl verify -CAfile "$T/certs/ca_cert.pem" "$T/certs/controller-diana/cert.pem" >/dev/null || fail "identity not signed by the CA"
# Renewal and a new agent with the same CA (--keep-ca): the CA is unchanged and signs the new identity.
cp -r "$T/certs" "$T/renewed"
timeout 30 "$TDSWITCH_BIN/tdswitch-certs" "$T/renewed" --keep-ca --agents diana,newagent >/dev/null || fail "--keep-ca failed"
cmp -s "$T/certs/ca_cert.pem" "$T/renewed/ca_cert.pem" || fail "--keep-ca changed the CA"
openssl verify -CAfile "$T/certs/ca_cert.pem" "$T/renewed/controller-newagent/cert.pem" >/dev/null || fail "--keep-ca: not signed by the old CA"

# A folder without the identities is refused before anything runs, naming what is missing.
mkdir -p "$T/empty"
set +e
out=$(timeout 30 "$TDSWITCH_BIN/tdswitch-launch" hallway-deploy --out "$T/bad" --secure "$T/empty" --llp "$LLP" \
      --hlp "$HLP" --episodes 2 --quiet 2>&1)
rc=$?
set -e
[ $rc -eq 2 ] || fail "an empty --secure folder: exit $rc, expected 2 ($out)"
grep -q "no identity 'plant'" <<<"$out" || fail "an empty --secure folder: unclear message: $out"

episodes=30
args=(--episodes "$episodes" --seed 7 --llp "$LLP" --hlp "$HLP" --quiet)
timeout 120 "$TDSWITCH_BIN/tdswitch" run hallway-deploy --out "$T/inproc" "${args[@]}"

run="$RUN_PREFIX-sec"
# The probes start first and outlive the run (it takes a few seconds with its start-up).
timeout 60 "$PROBE" "$run" 12 > "$T/anon.txt" 2> "$T/anon.err" & STARTED+=($!); anon=$!
timeout 60 "$PROBE" "$run" 12 --agent-partition diana > "$T/anon2.txt" 2> "$T/anon2.err" & STARTED+=($!); anon2=$!
timeout 60 "$PROBE" "$run" 12 --secure "$T/certs" --identity monitor --read-all > "$T/mon.txt" 2> "$T/mon.err" & STARTED+=($!); mon=$!
timeout 60 "$PROBE" "$run" 12 --secure "$T/certs" --identity controller-diana --write SwitchDecision \
  > "$T/ctl.txt" 2> "$T/ctl.err" & STARTED+=($!); ctl=$!
timeout 60 "$PROBE" "$run" 12 --secure "$T/certs" --identity controller-diana --agent-partition sharon \
  --write AgentCommand,EpisodeReport > "$T/ctl2.txt" 2> "$T/ctl2.err" & STARTED+=($!); ctl2=$!
sleep 1
timeout 120 "$TDSWITCH_BIN/tdswitch-launch" hallway-deploy --out "$T/dds" --pace lockstep --run "$run" \
  --secure "$T/certs" "${args[@]}" || { tail -n 5 "$T"/dds/logs/*.log >&2; fail "secure tdswitch-launch failed"; }
wait "$anon" || fail "the anonymous probe failed: $(cat "$T/anon.err")"
wait "$anon2" || fail "the second anonymous probe failed: $(cat "$T/anon2.err")"
wait "$ctl2" || fail "the second controller probe failed: $(cat "$T/ctl2.err")"
wait "$mon" || fail "the monitor probe failed: $(cat "$T/mon.err")"
wait "$ctl" || fail "the controller probe failed: $(cat "$T/ctl.err")"

cmp "$T/inproc/episodes.csv" "$T/dds/episodes.csv" || fail "secure lockstep episodes.csv differs from in-process"
grep -q '"dropped_invalid": 0' "$T/dds/summary.json" || fail "the plant received foreign samples (dropped_invalid)"
check_plant_drops "$T/dds/summary.json"

# Without credentials: 7 topics, each with a reader and a writer that wrote, none matched, nothing read.
for f in anon anon2; do
  [ "$(grep -c '^probe ' "$T/$f.txt")" -eq 7 ] || fail "anonymous probe: $(cat "$T/$f.txt" "$T/$f.err")"
  grep '^probe ' "$T/$f.txt" | grep -v 'reader=ok writer=ok read=0 written=[1-9][0-9]* matched_writers=0 matched_readers=0$' \
    && fail "an unauthenticated participant read, wrote or matched (above, $f)"
done
# The monitor's identity: it reads the run (so a probe does see a secure run it may see) ...
grep -q '^probe EpisodeStart .*reader=ok .*read=[1-9]' "$T/mon.txt" || fail "monitor identity read nothing: $(cat "$T/mon.txt")"
grep -q '^probe AgentCommand .*reader=ok .*read=[1-9]' "$T/mon.txt" || fail "monitor identity read no command: $(cat "$T/mon.txt")"
# ... and may write nothing.
[ "$(grep -c '^probe .* writer=refused ' "$T/mon.txt")" -eq 7 ] || fail "monitor identity could write: $(cat "$T/mon.txt")"
grep -qi "writer refused: .*not allowed by security" "$T/mon.err" || fail "monitor identity: no refusal by security: $(cat "$T/mon.err")"
# A controller's identity may not write SwitchDecision.
grep -q '^probe SwitchDecision .*writer=refused ' "$T/ctl.txt" || fail "controller identity wrote SwitchDecision: $(cat "$T/ctl.txt")"
# ... nor another agent's commands and reports (per-agent partitions) ...
grep -q '^probe AgentCommand .*writer=refused ' "$T/ctl2.txt" || fail "controller-diana wrote sharon's commands: $(cat "$T/ctl2.txt")"
grep -q '^probe EpisodeReport .*writer=refused ' "$T/ctl2.txt" || fail "controller-diana wrote sharon's reports: $(cat "$T/ctl2.txt")"
# ... while in its own partition it may (outside the run: nothing is written to it).
timeout 30 "$PROBE" "$run-own" 0 --secure "$T/certs" --identity controller-diana --agent-partition diana \
  --write AgentCommand,EpisodeReport > "$T/ctl3.txt" 2> "$T/ctl3.err" || fail "own-partition probe failed: $(cat "$T/ctl3.err")"
grep -q '^probe AgentCommand .*writer=ok ' "$T/ctl3.txt" || fail "controller-diana may not write its own commands: $(cat "$T/ctl3.txt" "$T/ctl3.err")"
grep -q '^probe EpisodeReport .*writer=ok ' "$T/ctl3.txt" || fail "controller-diana may not write its own reports: $(cat "$T/ctl3.txt" "$T/ctl3.err")"
echo "OK: secure lockstep == in-process ($(rows "$T/dds/episodes.csv") rows); anonymous probe: nothing read or matched on 7 topics;"
echo "    monitor identity: reads, 7 writers refused; controller-diana: SwitchDecision writer refused ($(grep SwitchDecision "$T/ctl.err" | head -n 1)),"
echo "    AgentCommand and EpisodeReport refused in sharon's partition, allowed in its own"
