#!/usr/bin/env bash
# switch.mode=off: no episode learns and the LLP weights stay exactly as loaded;
# switch.mode=on: every episode learns and the weights move; the learned switch writes its outputs.
source "$(dirname "$0")/common.sh"
run() { run_t 300 "$TDSWITCH" run "$@" --quiet; }
column() {  # column FILE NAME: the distinct values of a column
  python3 -c "import csv,sys; print(' '.join(sorted({r[sys.argv[2]] for r in csv.DictReader(open(sys.argv[1]))})))" "$1" "$2"
}

run hallway-pretrain --out "$WORK/p" --episodes 300 --set pretrain.eval_episodes=0
LLP="$WORK/p/policies/llp.tdp"
run hallway-deploy --out "$WORK/off" --llp "$LLP" --set switch.mode=off --episodes 120
[ "$(column "$WORK/off/episodes.csv" learning_on)" = "0" ] || fail "mode off: some episode learned"
cmp -s "$LLP" "$WORK/off/policies/llp.tdp" || fail "mode off: the LLP weights changed"
[ "$(wc -l <"$WORK/off/episodes.csv")" -eq 241 ] || fail "mode off: expected 240 rows and a header"

run hallway-deploy --out "$WORK/on" --llp "$LLP" --set switch.mode=on --episodes 120
[ "$(column "$WORK/on/episodes.csv" learning_on)" = "1" ] || fail "mode on: some episode did not learn"
! cmp -s "$LLP" "$WORK/on/policies/llp.tdp" || fail "mode on: the LLP weights did not change"

run hallway-switch-train --out "$WORK/st" --llp "$LLP" --episodes 200 --set switch_train.change_every=50
[ "$(column "$WORK/st/episodes.csv" learning_on)" = "0 1" ] || fail "learned switch in training: expected both on and off episodes"
python3 - "$WORK/st/summary.json" <<'PY' || fail "switch-train summary lacks its changes"
import json, sys
s = json.load(open(sys.argv[1]))
assert [c["episode"] for c in s["changes"]] == [51, 101, 151], s["changes"]
PY
echo "switch modes do what they say"
