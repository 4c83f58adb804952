#!/usr/bin/env bash
# The cross-LLP protocol (`tdswitch evaluate --pretrain-seeds`) on a small budget, beyond the tuning
# set: the switch defaults were tuned on the LLPs of pretraining seeds 1-5 with deployment seeds
# 11-13 (docs/switch.md), so this uses the held-out LLP 7 and deployment seed 14. The default
# pipeline's switch must react within 20 episodes of the first failure after every breaking change
# of `hard`, learn in under half of the episodes, beat learning off, and collapse in no segment
# (`tdswitch evaluate`'s per-segment verdicts: a whole-run mean hides one collapsed segment). Also:
# the tables are written, a second call reuses every run, and bad arguments are refused.
source "$(dirname "$0")/common.sh"
args=(evaluate --out "$WORK/ev" --pretrain-seeds 7 --switch-seeds 1 --seeds 14 --schedules hard --modes learned,off
      --set pretrain.eval_episodes=0 --set switch_train.episodes=20000 --quiet)
run_t 600 "$TDSWITCH" "${args[@]}"
for f in cross_evaluation.md cross_evaluation.json pretrain/seed7/policies/llp.tdp switch-train/llp7-seed1/policies/hlp.tdp \
         runs/llp7/hard/learned-st1-seed14/summary.json runs/llp7/hard/off-seed14/episodes.csv; do
  [ -s "$WORK/ev/$f" ] || fail "evaluate did not write $f"
done
python3 - "$WORK/ev/cross_evaluation.json" <<'PY' || fail "the learned switch did not react for LLP 7, or collapsed (table: $WORK/ev/cross_evaluation.md)"
import json, sys
t = json.load(open(sys.argv[1]))["per_llp"]["7"]
learned, off = t["learned"], t["off"]
print("breaking changes", learned["breaking_changes"], "reacted within 20", learned["reacted_within_20"],
      "learning fraction", learned["learning_fraction"]["mean"], "success", learned["success"]["mean"],
      "off", off["success"]["mean"], "segments", learned["segments"])
assert learned["breaking_changes"] >= 1, "no change broke the policy: the test proves nothing"
assert learned["reacted_within_20"] == learned["breaking_changes"]
assert learned["learning_fraction"]["mean"] < 0.5
assert learned["success"]["mean"] > off["success"]["mean"]
assert learned["segments"]["segments"] >= 2, "fewer than two segments judged: the test proves nothing"
assert learned["segments"]["collapses"] == 0, "the learned switch collapsed in %d segment(s)" % learned["segments"]["collapses"]
PY
# A second call finds every run done: nothing is run or rewritten.
before=$(stat -c %Y "$WORK/ev/runs/llp7/hard/learned-st1-seed14/summary.json" "$WORK/ev/switch-train/llp7-seed1/summary.json")
start=$(date +%s)
run_t 60 "$TDSWITCH" "${args[@]}"
after=$(stat -c %Y "$WORK/ev/runs/llp7/hard/learned-st1-seed14/summary.json" "$WORK/ev/switch-train/llp7-seed1/summary.json")
[ "$before" = "$after" ] || fail "the second evaluate ran again what was done"
[ $(( $(date +%s) - start )) -le 5 ] || fail "the second evaluate took more than 5 s"
# Bad arguments: one line naming what was wrong, exit 2.
expect_refusal() {
  local what=$1; shift
  set +e; out=$(run_t 30 "$TDSWITCH" "$@" 2>&1); rc=$?; set -e
  [ $rc -eq 2 ] || fail "$what: exit $rc, expected 2 ($out)"
  grep -q "$what" <<<"$out" || fail "message does not name '$what': $out"
}
expect_refusal "not a hallway schedule" evaluate --out "$WORK/bad" --pretrain-seeds 7 --schedules nope
expect_refusal "drop --llp" evaluate --out "$WORK/bad" --pretrain-seeds 7 --llp "$WORK/ev/pretrain/seed7/policies/llp.tdp"
expect_refusal "switch.mode" evaluate --out "$WORK/bad" --pretrain-seeds 7 --modes learned,sometimes
echo "cross-LLP evaluation: ok"
