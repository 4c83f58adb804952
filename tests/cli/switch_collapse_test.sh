#!/usr/bin/env bash
# A TD-only switch collapses where the default switch (outcome-aware, with the LLP's span review) does
# not, at the same small budget, on a tuning LLP (pretraining seed 2; docs/results/notes/outcome-switch-rounds.md).
# The switches are trained for 20,000 episodes with one candidate (switch seed 1) and deployed on
# `hard` with seed 13. In the segment after the third change (episode 1501: m 0.1, b 0.01) the TD-only
# switch without the review, learning deployed with llp.sigma (as the first waves ran it) must end its last 100
# episodes more than 0.05 below both `off` and `on` (a collapse). The default switch must not; the
# same trained TD-only switch deployed with the review on must end that segment at least 0.5 higher
# (measured: 0.00 and 0.94), and the review must have undone a span there. `tdswitch evaluate` judges every segment; the test reads its verdicts. Fails if the
# default switch loses the outcome or the review, if the review stops undoing the span that breaks
# the agent here, or if the segment judgement stops seeing a collapse.
source "$(dirname "$0")/common.sh"
here=$(cd "$(dirname "$0")/../.." && pwd)
run_t 300 "$TDSWITCH" run hallway-pretrain --out "$WORK/pre" --seed 2 --quiet
llp="$WORK/pre/policies/llp.tdp"
budget=(--set switch_train.episodes=20000 --set switch_train.candidates=1 --seed 1 --quiet)
td=(--config "$here/configs/td-switch.yaml" --set llp.review_after=0 --set llp.review_fallback_in=none
  --set llp.deploy_sigma=0.9)
review=(--set llp.review_after=20)
run_t 300 "$TDSWITCH" run hallway-switch-train --out "$WORK/st-default" --llp "$llp" "${budget[@]}"
run_t 300 "$TDSWITCH" run hallway-switch-train --out "$WORK/st-td" --llp "$llp" "${td[@]}" "${budget[@]}"
deploy() {  # NAME, the switch training it deploys, then its config flags
  local name=$1 trained=$2
  shift 2
  run_t 300 "$TDSWITCH" evaluate --out "$WORK/ev-$name" --llp "$llp" --hlp "$WORK/st-$trained/policies/hlp.tdp" \
    --seeds 13 --modes learned,off,on --set env.schedule=hard "$@" --quiet
}
deploy default default
deploy td td "${td[@]}"
deploy td-review td "${td[@]}" "${review[@]}"
python3 - "$WORK"/ev-{default,td,td-review}/evaluation.json <<'PY' || fail "see $WORK/ev-*/evaluation.md"
import json, sys
default, td, td_review = (json.load(open(p)) for p in sys.argv[1:])
def verdict(t):
    for b in t["bad_segments"]:
        if b["mode"] == "learned" and b["episode"] == 1501:
            return b
    return None
def tail(t, mode):
    run = next(r for r in t["runs"] if r["mode"] == mode)
    return next(c for c in run["changes"] if c["episode"] == 1501)["last100_success"]
for name, t in (("td-only", td), ("td-only with the review", td_review), ("default", default)):
    print(f"{name}: segment from 1501, tail {tail(t, 'learned'):.2f}; off {tail(t, 'off'):.2f}, on {tail(t, 'on'):.2f}")
b = verdict(td)
assert b is not None and b["collapse"], "the TD-only switch did not collapse in the segment from episode 1501"
b = verdict(default)
assert b is None or not b["collapse"], "the default switch collapsed in the segment from episode 1501"
assert tail(td_review, "learned") >= tail(td, "learned") + 0.5, "the review did not lift the TD-only switch's segment"
assert default["modes"]["learned"]["segments"]["collapses"] == 0, "the default switch collapsed in another segment"
PY
python3 - "$WORK/ev-td-review/runs/learned-seed13/summary.json" <<'PY' || fail "the review undid no span"
import json, sys
agents = json.load(open(sys.argv[1]))["agents"]
undone = {a: v["learning_spans_reviewed"]["undone"] for a, v in agents.items()}
print("spans undone by the review:", undone)
assert all(n >= 1 for n in undone.values())
PY
echo "OK: the TD-only switch without the review collapses from episode 1501; the review lifts it; the default switch does not collapse"
