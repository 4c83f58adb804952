#!/usr/bin/env bash
# Learning works: a small pretraining budget lifts the greedy success ratio from nothing (an
# untrained LLP pushes with force 0 and never reaches the end) to at least 0.8.
source "$(dirname "$0")/common.sh"
greedy() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['greedy_evaluation']['success_ratio'])" "$1/summary.json"; }

run_t 300 "$TDSWITCH" run hallway-pretrain --out "$WORK/untrained" --episodes 1 --set pretrain.checkpoint_every=0 --quiet
run_t 300 "$TDSWITCH" run hallway-pretrain --out "$WORK/trained" --episodes 5000 --seed 1 --quiet
before=$(greedy "$WORK/untrained"); after=$(greedy "$WORK/trained")
echo "greedy success: untrained $before, after 5000 episodes $after"
python3 -c "import sys; b, a = map(float, sys.argv[1:]); sys.exit(0 if b < 0.1 and a >= 0.8 else 1)" "$before" "$after" \
  || fail "learning broke: greedy success $before untrained, $after trained (need < 0.1 and >= 0.8)"
