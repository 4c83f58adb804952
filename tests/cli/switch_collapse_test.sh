#!/usr/bin/env bash
# A TD-only switch collapses where the default (outcome-aware) switch does not, at the same small
# budget, on a tuning LLP (pretraining seed 2; docs/results/outcome-switch.md). Both switches are
# trained for 20,000 episodes with one candidate (switch seed 1) and deployed on `hard` with seed 13.
# In the segment after the third change (episode 1501: m 0.1, b 0.01) the TD-only switch's last 100
# episodes must succeed more than 0.05 below both `off` and `on` (a collapse), and the default's must
# not. `tdswitch evaluate` judges every segment; the test reads its verdicts. Fails if the default
# switch loses the outcome (it then collapses like the TD-only one), or if the segment judgement
# stops seeing a collapse.
source "$(dirname "$0")/common.sh"
here=$(cd "$(dirname "$0")/../.." && pwd)
run_t 300 "$TDSWITCH" run hallway-pretrain --out "$WORK/pre" --seed 2 --quiet
llp="$WORK/pre/policies/llp.tdp"
budget=(--set switch_train.episodes=20000 --set switch_train.candidates=1 --seed 1 --quiet)
run_t 300 "$TDSWITCH" run hallway-switch-train --out "$WORK/st-default" --llp "$llp" "${budget[@]}"
run_t 300 "$TDSWITCH" run hallway-switch-train --out "$WORK/st-td" --llp "$llp" --config "$here/app/configs/td-switch.yaml" "${budget[@]}"
for kind in default td; do
  cfg=()
  [ "$kind" = td ] && cfg=(--config "$here/app/configs/td-switch.yaml")
  run_t 300 "$TDSWITCH" evaluate --out "$WORK/ev-$kind" --llp "$llp" --hlp "$WORK/st-$kind/policies/hlp.tdp" \
    --seeds 13 --modes learned,off,on --set env.schedule=hard "${cfg[@]}" --quiet
done
python3 - "$WORK/ev-default/evaluation.json" "$WORK/ev-td/evaluation.json" <<'PY' || fail "see $WORK/ev-*/evaluation.md"
import json, sys
default, td = (json.load(open(p)) for p in sys.argv[1:])
def verdict(t):
    for b in t["bad_segments"]:
        if b["mode"] == "learned" and b["episode"] == 1501:
            return b
    return None
def tail(t, mode):
    run = next(r for r in t["runs"] if r["mode"] == mode)
    return next(c for c in run["changes"] if c["episode"] == 1501)["last100_success"]
for name, t in (("td-only", td), ("default", default)):
    print(f"{name}: segment from 1501, tail {tail(t, 'learned'):.2f}; off {tail(t, 'off'):.2f}, on {tail(t, 'on'):.2f}")
b = verdict(td)
assert b is not None and b["collapse"], "the TD-only switch did not collapse in the segment from episode 1501"
b = verdict(default)
assert b is None or not b["collapse"], "the default switch collapsed in the segment from episode 1501"
assert default["modes"]["learned"]["segments"]["collapses"] == 0, "the default switch collapsed in another segment"
PY
echo "OK: the TD-only switch collapses from episode 1501, the default switch does not"
