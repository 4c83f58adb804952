#!/usr/bin/env bash
# The learned switch reacts to a breaking change: with a small budget (an LLP pretrained for 20,000
# episodes, a switch trained for 20,000), deployed on the hard schedule, it must switch learning on
# within 20 episodes of the first failure after every change that breaks the policy (one whose
# segment succeeds < 95 % with learning off), learn in under half of the episodes, beat learning
# off, and collapse in no segment (the per-segment verdicts of `tdswitch evaluate`, as
# cli.switch_collapse reads them: a whole-run mean hides one collapsed segment). A regression check
# on the tuning set: pretraining seed 1 is tuning LLP 1 (docs/switch.md); cli.cross_llp checks a
# held-out LLP. Fails if the switch stops reacting (e.g. stays off, or its inputs lose the signal).
source "$(dirname "$0")/common.sh"
run_t 300 "$TDSWITCH" run hallway-pretrain --out "$WORK/pre" --episodes 20000 --set pretrain.eval_episodes=0 --quiet
run_t 300 "$TDSWITCH" run hallway-switch-train --out "$WORK/st" --llp "$WORK/pre/policies/llp.tdp" --episodes 20000 --quiet
run_t 300 "$TDSWITCH" evaluate --out "$WORK/ev" --llp "$WORK/pre/policies/llp.tdp" --hlp "$WORK/st/policies/hlp.tdp" \
  --seeds 1 --modes learned,off --quiet
python3 - "$WORK/ev/evaluation.json" <<'PY' || fail "the learned switch did not react, or collapsed (table: $WORK/ev/evaluation.md)"
import json, sys
t = json.load(open(sys.argv[1]))["modes"]
learned, off = t["learned"], t["off"]
print("breaking changes", learned["breaking_changes"], "reacted within 20", learned["reacted_within_20"],
      "learning episodes", learned["learning_episodes"]["mean"], "success", learned["success"]["mean"],
      "off", off["success"]["mean"])
assert learned["breaking_changes"] >= 1, "no change broke the policy: the test proves nothing"
assert learned["reacted_within_20"] == learned["breaking_changes"]
assert learned["learning_episodes"]["mean"] < 1000
assert learned["success"]["mean"] > off["success"]["mean"]
segments = learned["segments"]
print("segments", segments)
assert segments["segments"] >= 2, "fewer than two segments judged: the test proves nothing"
assert segments["collapses"] == 0, "the learned switch collapsed in %d segment(s)" % segments["collapses"]
PY
