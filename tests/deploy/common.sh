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
