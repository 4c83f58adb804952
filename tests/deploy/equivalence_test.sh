# Equivalence: `tdswitch-launch X --pace lockstep` and `tdswitch run X` with the same seed, config,
# --llp and --hlp write byte-identical episodes.csv. $1: hallway or territory; $2: episodes; more:
# --set assignments (a baseline switch.mode: then without --hlp).
source "$(dirname "$0")/common.sh"
game=$1
episodes=$2
shift 2
make_policies "$game"
args=(--episodes "$episodes" --seed 7 --llp "$LLP" --quiet)
case " $* " in *" switch.mode="*) ;; *) args+=(--hlp "$HLP") ;; esac
for s in "$@"; do args+=(--set "$s"); done
timeout 120 "$TDSWITCH_BIN/tdswitch" run "$game-deploy" --out "$T/inproc" "${args[@]}"
timeout 120 "$TDSWITCH_BIN/tdswitch-launch" "$game-deploy" --out "$T/dds" --pace lockstep --run "$RUN_PREFIX-eq" "${args[@]}" \
  || { tail -n 5 "$T"/dds/logs/*.log >&2; fail "tdswitch-launch failed"; }
cmp "$T/inproc/episodes.csv" "$T/dds/episodes.csv" || fail "episodes.csv differ"
[ "$(rows "$T/dds/episodes.csv")" -gt "$episodes" ] || fail "too few rows"
grep -q '"dropped_invalid": 0' "$T/dds/summary.json" || fail "invalid samples in a clean run"
# A launch writes the policy files `tdswitch run` writes, and they are accepted back by --llp/--hlp.
for f in "$T"/inproc/policies/*.tdp; do
  cmp "$f" "$T/dds/policies/$(basename "$f")" || fail "policies/$(basename "$f") differs from tdswitch run's"
done
ls "$T"/dds/policies/llp_*.tdp >/dev/null 2>&1 && fail "per-agent policy parts left behind"
check_plant_drops "$T/dds/summary.json"
python3 - "$T/dds/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
for role, n in s["nodes"].items():
    assert n["status"] == "complete" and n["dropped"]["foreign_writer"] == 0 and n["dropped"]["invalid"] == 0, (role, n)
PY
echo "OK: $game-deploy $*, $episodes episodes, lockstep DDS == in-process ($(rows "$T/dds/episodes.csv") rows)"
