#!/usr/bin/env bash
# Same seed and config: byte-identical episodes.csv; another seed: a different one. Covers the
# pretrain, switch-train and deploy paths (learning on, the learned switch training, frozen).
source "$(dirname "$0")/common.sh"
run() { run_t 300 "$TDSWITCH" run "$@" --quiet; }

run hallway-pretrain --out "$WORK/p1" --seed 5 --episodes 400 --set pretrain.checkpoint_every=200
run hallway-pretrain --out "$WORK/p2" --seed 5 --episodes 400 --set pretrain.checkpoint_every=200
run hallway-pretrain --out "$WORK/p3" --seed 6 --episodes 400 --set pretrain.checkpoint_every=200
cmp "$WORK/p1/episodes.csv" "$WORK/p2/episodes.csv" || fail "pretrain: same seed, different episodes.csv"
cmp -s "$WORK/p1/policies/llp.tdp" "$WORK/p2/policies/llp.tdp" || fail "pretrain: same seed, different policy file"
! cmp -s "$WORK/p1/episodes.csv" "$WORK/p3/episodes.csv" || fail "pretrain: seeds 5 and 6 gave the same episodes.csv"

LLP="$WORK/p1/policies/llp.tdp"
for seed in 7 7 8; do
  run hallway-switch-train --out "$WORK/s$seed-$RANDOM" --llp "$LLP" --seed $seed --episodes 300 --set switch_train.change_every=100
done
set -- "$WORK"/s7-*
cmp "$1/episodes.csv" "$2/episodes.csv" || fail "switch-train: same seed, different episodes.csv"
cmp -s "$1/policies/hlp.tdp" "$2/policies/hlp.tdp" || fail "switch-train: same seed, different HLP file"
! cmp -s "$1/episodes.csv" "$WORK"/s8-*/episodes.csv || fail "switch-train: seeds 7 and 8 gave the same episodes.csv"

HLP="$1/policies/hlp.tdp"
run hallway-deploy --out "$WORK/d1" --llp "$LLP" --hlp "$HLP" --seed 9 --episodes 300
run hallway-deploy --out "$WORK/d2" --llp "$LLP" --hlp "$HLP" --seed 9 --episodes 300
cmp "$WORK/d1/episodes.csv" "$WORK/d2/episodes.csv" || fail "deploy: same seed, different episodes.csv"
echo "deterministic"
