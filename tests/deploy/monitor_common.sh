# Shared by the tdswitch-monitor tests: common.sh, a small pretrained LLP (threshold switch: no HLP
# needed) and the monitor binary. Each monitor started in the background goes into STARTED.
source "$(dirname "$0")/common.sh"
MON="$TDSWITCH_BIN/tdswitch-monitor"
[ -x "$MON" ] || fail "no tdswitch-monitor in $TDSWITCH_BIN"
pretrain() {  # $1: game -> $LLP
  timeout 60 "$TDSWITCH_BIN/tdswitch" run "$1-pretrain" --out "$T/pre-$1" --episodes 300 --quiet
  LLP="$T/pre-$1/policies/llp.tdp"
}
# Starts a realtime launch in the background: $1 game, $2 run suffix, $3 episodes, more: --set k=v.
launch_realtime() {
  local game=$1 name=$2 episodes=$3
  shift 3
  RUN="$RUN_PREFIX-$name"
  OUT="$T/$name"
  timeout 90 "$TDSWITCH_BIN/tdswitch-launch" "$game-deploy" --out "$OUT" --pace realtime --run "$RUN" \
    --episodes "$episodes" --llp "$LLP" --set switch.mode=threshold "$@" --quiet > "$T/$name.launch.log" 2>&1 &
  LAUNCH=$!
  STARTED+=($LAUNCH)
}
# The median "average rate" of hz output file $1 (at least 3 windows): one stall of a loaded host
# lowers one window's rate; a wrong rate computation moves them all.
median_rate() {
  python3 - "$1" <<'PY'
import re, statistics, sys
rates = [float(m) for m in re.findall(r"average rate: ([0-9.]+) Hz", open(sys.argv[1]).read())]
if len(rates) < 3:
    sys.exit(f"{sys.argv[1]}: {len(rates)} hz windows, want at least 3")
print(statistics.median(rates))
PY
}
