# Mixed vendors (issue 25): a Cyclone plant and switch, a Cyclone controller for the first agent and
# tdswitch-controller-fastdds (eProsima Fast DDS 2.9) for the second.
#   $1 = launch GAME EPISODES   tdswitch-launch --controller-exe AGENT=tdswitch-controller-fastdds:
#                               episodes.csv and the policies equal `tdswitch run`'s byte for byte
#   $1 = by-hand GAME EPISODES  the same with the nodes started by hand; meanwhile
#                               `tdswitch-monitor list` shows the Fast DDS participant with its role
# Skipped (77) where the Fast DDS controller is not built.
source "$(dirname "$0")/common.sh"
FASTDDS="$TDSWITCH_BIN/tdswitch-controller-fastdds"
[ -x "$FASTDDS" ] || { echo "SKIP: tdswitch-controller-fastdds not built (no Fast DDS)"; exit 77; }
mode=$1
game=$2
episodes=$3
case $game in  # the agents, and the switch units (switch.scope: team in the hallway, agent in the territory)
  hallway) first=diana second=sharon units=(team) ;;
  territory) first=invader second=defender units=(invader defender) ;;
  *) fail "unknown game $game" ;;
esac
# No Cyclone in the Fast DDS controller.
if grep -q libddsc <<<"$(ldd "$FASTDDS")"; then fail "tdswitch-controller-fastdds links libddsc"; fi

make_policies "$game"
args=(--episodes "$episodes" --seed 7 --llp "$LLP" --quiet)
timeout 120 "$TDSWITCH_BIN/tdswitch" run "$game-deploy" --out "$T/inproc" "${args[@]}" --hlp "$HLP"

case $mode in
  launch)
    timeout 150 "$TDSWITCH_BIN/tdswitch-launch" "$game-deploy" --out "$T/dds" --pace lockstep --run "$RUN_PREFIX-mx" \
      --controller-exe "$second=tdswitch-controller-fastdds" "${args[@]}" --hlp "$HLP" \
      || { tail -n 5 "$T"/dds/logs/*.log >&2; fail "mixed tdswitch-launch failed"; }
    out="$T/dds"
    grep -q "controller/$second" "$out/logs/pids.txt" || fail "no controller/$second in pids.txt"
    pid=$(awk -v r="controller/$second" '$1 == r {print $2}' "$out/logs/pids.txt")
    for f in "$T"/inproc/policies/*.tdp; do
      cmp "$f" "$out/policies/$(basename "$f")" || fail "policies/$(basename "$f") differs from tdswitch run's"
    done
    ;;
  by-hand)
    R="$RUN_PREFIX-hand"
    out="$T/hand"
    mkdir -p "$out"
    common=("$game-deploy" --run "$R" --episodes "$episodes" --seed 7 --startup-timeout 20)
    for u in "${units[@]}"; do
      "$TDSWITCH_BIN/tdswitch-switch" "${common[@]}" --agent "$u" --hlp "$HLP" --out "$out" > "$T/switch-$u.log" 2>&1 &
      STARTED+=($!)
    done
    "$TDSWITCH_BIN/tdswitch-controller" "${common[@]}" --agent "$first" --llp "$LLP" --out "$out" > "$T/c1.log" 2>&1 &
    STARTED+=($!)
    c1=$!
    "$FASTDDS" "${common[@]}" --agent "$second" --llp "$LLP" --out "$out" > "$T/c2.log" 2>&1 &
    STARTED+=($!)
    c2=$!
    "$TDSWITCH_BIN/tdswitch-plant" "${common[@]}" --out "$out" --quiet > "$T/plant.log" 2>&1 &
    STARTED+=($!)
    plant=$!
    # While it runs: the monitor lists the Fast DDS participant with its role.
    listed=0
    for _ in $(seq 1 20); do
      if timeout 20 "$TDSWITCH_BIN/tdswitch-monitor" --run "$R" --timeout 5 list > "$T/list.txt" 2>&1 &&
         grep -q "controller/$second" "$T/list.txt"; then listed=1; break; fi
      kill -0 "$plant" 2>/dev/null || break
      sleep 0.5
    done
    for p in "$plant" "$c1" "$c2"; do
      timeout 150 tail --pid="$p" -f /dev/null || fail "a node did not end within 150 s"
    done
    wait "$plant" || { tail -n 5 "$T"/*.log >&2; fail "the plant failed"; }
    wait "$c2" || { tail -n 5 "$T/c2.log" >&2; fail "the Fast DDS controller failed"; }
    wait "$c1" || fail "the Cyclone controller failed"
    [ "$listed" = 1 ] || { cat "$T/list.txt" >&2; fail "tdswitch-monitor list did not show controller/$second"; }
    echo "--- tdswitch-monitor list (during the run):"
    grep -E "controller/$second|participants|plant|controller/$first" "$T/list.txt" | head -12
    pid=$c2
    ;;
  *) fail "unknown mode $mode" ;;
esac

cmp "$T/inproc/episodes.csv" "$out/episodes.csv" || fail "episodes.csv differ"
[ "$(rows "$out/episodes.csv")" -gt "$episodes" ] || fail "too few rows"
python3 - "$out" "$second" <<'PY'
import json, sys, pathlib
out, second = pathlib.Path(sys.argv[1]), sys.argv[2]
node = json.load(open(out / "nodes" / f"controller-{second}.json"))
assert node["status"] == "complete", node
assert node["dropped"]["invalid"] == 0 and node["dropped"]["foreign_writer"] == 0, node
PY
echo "OK: $mode $game-deploy, $episodes episodes, Cyclone plant/switch/controller $first + Fast DDS controller $second == in-process ($(rows "$out/episodes.csv") rows)"
