# Shared by the deploy tests (processes over DDS). Each test: its own temporary folder, its own run
# ids, a timeout on every command, and every process it started killed by pid at the end.
set -euo pipefail
: "${TDSWITCH_BIN:?set TDSWITCH_BIN to the bin folder of the build}"
unset CYCLONEDDS_URI  # the nodes apply their embedded loopback config
T=$(mktemp -d /tmp/tdswitch-deploy.XXXXXX)
STARTED=()
RUN_PREFIX="t$$-$(date +%s%N | tail -c 7)"

kill_ours() {  # $1: pid; only while it is still one of ours (a tdswitch or test process)
  local pid=$1
  [ -r "/proc/$pid/cmdline" ] || return 0
  if tr '\0' ' ' < "/proc/$pid/cmdline" | grep -q -e tdswitch -e rogue_publisher; then kill -9 "$pid" 2>/dev/null || true; fi
}
cleanup() {
  local p f role pid
  for p in "${STARTED[@]:-}"; do [ -n "$p" ] && kill_ours "$p"; done
  for f in "$T"/*/logs/pids.txt; do
    [ -f "$f" ] || continue
    while read -r role pid; do kill_ours "$pid"; done < "$f"
  done
  wait 2>/dev/null || true
  rm -rf "$T"
}
trap cleanup EXIT

fail() { echo "FAIL: $*" >&2; exit 1; }

# Small LLP and HLP files of game $1 into $T/pre-$1 and $T/st-$1 (in-process, a second or two).
make_policies() {
  local game=$1
  timeout 120 "$TDSWITCH_BIN/tdswitch" run "$game-pretrain" --out "$T/pre-$game" --episodes "${PRETRAIN_EPISODES:-300}" --quiet
  timeout 120 "$TDSWITCH_BIN/tdswitch" run "$game-switch-train" --out "$T/st-$game" --episodes "${SWITCH_EPISODES:-100}" \
    --llp "$T/pre-$game/policies/llp.tdp" --set switch_train.validate_every=0 --quiet
  LLP="$T/pre-$game/policies/llp.tdp"
  HLP="$T/st-$game/policies/hlp.tdp"
}

rows() { wc -l < "$1"; }

# The machine's own wake-ups during a timing run (tests/deploy/machine_baseline.py reads them):
# cyclictest on CPU $1 at period $2 us for at most $3 s, into $4.txt (--spike=1: every wake-up with
# its CLOCK_MONOTONIC time) and $4.json. setsid: a background job of a script ignores SIGINT, and
# cyclictest prints its spikes only when it ends on one.
start_cyclictest() {
  command -v cyclictest > /dev/null || fail "cyclictest not found (apt-get install rt-tests)"
  CYC_OUT=$4
  setsid cyclictest -q --default-system -a "$1" -i "$2" -D "$3" --spike=1 --spike-nodes=200000 --json="$4.json" \
    > "$4.txt" 2> "$4.err" &
  CYCLICTEST=$!
  STARTED+=($CYCLICTEST)
  sleep 1  # its handlers are in place, and its first wake-ups come before the run's first tick
}
stop_cyclictest() {
  local i
  kill -INT "$CYCLICTEST" 2> /dev/null || true
  for i in $(seq 100); do kill -0 "$CYCLICTEST" 2> /dev/null || break; sleep 0.1; done
  kill -0 "$CYCLICTEST" 2> /dev/null && { kill -9 "$CYCLICTEST"; fail "cyclictest did not stop within 10 s"; }
  wait "$CYCLICTEST" || fail "cyclictest failed: $(cat "$CYC_OUT.err")"
}
BASELINE_PY="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"

# The plant's refused samples in a clean run ($1: its summary.json). A stale or duplicate command is
# a controller's second answer to an observation the plant re-sent after a stall (one re-send goes
# to every agent still pending, so at most one extra answer per agent and re-send); nothing may be
# invalid, foreign, from another run, from the future or for an unknown agent.
check_plant_drops() {
  /usr/bin/python3 - "$1" <<'PY' || fail "the plant refused samples a clean run cannot explain ($1)"
import json, sys
s = json.load(open(sys.argv[1]))
d, drop = s["dds"], s["dds"]["dropped"]
agents = sum(1 for role in s.get("nodes", {}) if role.startswith("controller/")) or 1
extra = drop["stale"] + drop["duplicate"]
bad = {k: drop[k] for k in ("invalid", "wrong_run", "future", "unknown_agent", "foreign_writer") if drop[k]}
if bad or extra > d["resent_observations"] * agents:
    print(f"dropped {drop}, {d['resent_observations']} observations re-sent to {agents} agents", file=sys.stderr)
    sys.exit(1)
PY
}
