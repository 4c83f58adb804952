# The launcher refuses what a node would refuse before it trains or starts anything (issue 37): an
# --hlp of the other game, an --hlp trained with another switch.input, an --llp of the other game.
# Each is given without the other policy, so that an accepted launch would first train it: no
# OUT/pretrain or OUT/switch-train is written, no node is started (no node log, no pids.txt).
source "$(dirname "$0")/common.sh"
make_policies territory
TERRITORY_LLP=$LLP
TERRITORY_HLP=$HLP
make_policies hallway

# $1: case name; $2: the text the error must hold; the rest: tdswitch-launch's arguments.
refused() {
  local name=$1 text=$2
  shift 2
  local out="$T/$name"
  if timeout 60 "$TDSWITCH_BIN/tdswitch-launch" hallway-deploy --out "$out" --pace lockstep --run "$RUN_PREFIX-$name" \
       --episodes 4 --quiet "$@" > "$T/$name.out" 2>&1; then
    fail "$name: the launch was accepted"
  fi
  echo "--- $name: tdswitch-launch printed:"
  cat "$T/$name.out"
  grep -qF -- "$text" "$T/$name.out" || fail "$name: the error does not say '$text'"
  [ ! -e "$out/pretrain" ] && [ ! -e "$out/switch-train" ] || fail "$name: a prerequisite was trained"
  [ -z "$(find "$out" -name '*.log' 2>/dev/null)" ] || fail "$name: a node was started (a log exists)"
  [ ! -e "$out/logs/pids.txt" ] || fail "$name: a node was started (pids.txt exists)"
}

refused hlp-of-the-territory "holds 'hlp/territory', expected 'hlp/hallway'" --hlp "$TERRITORY_HLP"
refused hlp-of-another-input "the HLP was trained with switch.input=" --hlp "$HLP" --set switch.input=level --set switch.reward=td
refused llp-of-the-territory "holds 'llp/territory', expected 'llp/hallway'" --llp "$TERRITORY_LLP"
echo "OK: every bad policy file refused before anything was trained or started"
