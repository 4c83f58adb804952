# What does not match, named (issue 25, item 4): the Fast DDS controller of the second hallway agent
# given one wrong setting on purpose (--wrong-qos POLICY, a test aid); the Cyclone plant must fail
# well within its start-up timeout, naming the topic, the peer (controller/sharon) and the policy.
#   $1: reliability | durability | partition | type (the fifth, data representation, cannot be put on
#   the wire by Fast DDS 2.9, which announces none: tests/deploy/endpoint_audit_test.cpp shows it
#   with a Cyclone peer)
# Skipped (77) where the Fast DDS controller is not built.
source "$(dirname "$0")/common.sh"
FASTDDS="$TDSWITCH_BIN/tdswitch-controller-fastdds"
[ -x "$FASTDDS" ] || { echo "SKIP: tdswitch-controller-fastdds not built (no Fast DDS)"; exit 77; }
policy=$1
case $policy in
  reliability) topic=tdswitch_AgentCommand words="reliability: the writer offers best-effort, the reader requests reliable" ;;
  durability) topic=tdswitch_EpisodeReport words="durability: the writer offers volatile, the reader requests transient-local" ;;
  partition) topic=tdswitch_AgentCommand words="partition: it is in 'tdswitch.$RUN_PREFIX-mm.agents.sharon'" ;;
  type) topic=tdswitch_AgentCommand words="type: it has type 'tdswitch::msg::AgentCommandV2'" ;;
  *) fail "unknown policy $policy" ;;
esac
STARTUP=20  # the start-up timeout: the mismatch must be named well before it ends
make_policies hallway
R="$RUN_PREFIX-mm"
common=(hallway-deploy --run "$R" --episodes 3 --seed 7 --startup-timeout "$STARTUP")
"$TDSWITCH_BIN/tdswitch-switch" "${common[@]}" --agent team --hlp "$HLP" --out "$T/o" > "$T/switch.log" 2>&1 &
STARTED+=($!)
"$TDSWITCH_BIN/tdswitch-controller" "${common[@]}" --agent diana --llp "$LLP" --out "$T/o" > "$T/c1.log" 2>&1 &
STARTED+=($!)
"$FASTDDS" "${common[@]}" --agent sharon --llp "$LLP" --out "$T/o" --wrong-qos "$policy" > "$T/c2.log" 2>&1 &
STARTED+=($!)
start=$(date +%s.%N)
set +e
timeout $((STARTUP + 20)) "$TDSWITCH_BIN/tdswitch-plant" "${common[@]}" --out "$T/o" --quiet > "$T/plant.log" 2>&1
rc=$?
set -e
took=$(python3 -c "import sys; print(f'{float(sys.argv[2]) - float(sys.argv[1]):.2f}')" "$start" "$(date +%s.%N)")
cat "$T/plant.log"
[ "$rc" = 1 ] || fail "the plant exited $rc, not 1"
grep -q "topic $topic: the [a-z]* of controller/sharon does not match the plant's [a-z]*: $words" "$T/plant.log" \
  || fail "the plant did not name topic $topic, controller/sharon and $policy"
python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) < float(sys.argv[2]) / 2 else 1)" "$took" "$STARTUP" \
  || fail "named after ${took} s: not well within the start-up timeout of $STARTUP s"
echo "OK: --wrong-qos $policy named by the plant in ${took} s (start-up timeout $STARTUP s)"
