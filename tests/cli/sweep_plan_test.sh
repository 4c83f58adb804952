#!/usr/bin/env bash
# Sweep plans without a cluster: `evaluate --plan` runs nothing and writes tdswitch run jobs in three
# stages (cross-LLP, and one LLP's deployments); `sweep run` + `sweep collect` give the same runs and tables as `evaluate --out`; collect
# refuses while jobs are missing; two collects at once both end with a whole report (a lock); a
# hand-edited plan (a missing file, a job list that does not parse, a job that is not a tdswitch
# run, a plan of another build) is refused naming the file and field, changing nothing; submit
# refuses a relative folder.
source "$(dirname "$0")/common.sh"
ARGS=(--pretrain-seeds 3 --switch-seeds 1 --seeds 1 --schedules hard --modes learned,off
      --set pretrain.episodes=400 --set pretrain.eval_episodes=0 --set switch_train.episodes=600
      --set switch_train.candidates=1 --set switch_train.validate_every=300 --set switch_train.validation_episodes=50
      --set switch_train.screen_episodes=5 --set switch.calibration_episodes=20 --quiet)
P=$WORK/plan; L=$WORK/local
grep -q "wrote the plan of 5 jobs in 3 stages" <<<"$(run_t 60 "$TDSWITCH" evaluate --plan "$P" "${ARGS[@]}")" || fail "plan"
[ ! -e "$P/pretrain/seed3/episodes.csv" ] || fail "--plan ran something"
/usr/bin/python3 - "$P" "$TDSWITCH" <<'PY' || fail "plan.json"
import json, os, sys
d, exe = sys.argv[1], os.path.realpath(sys.argv[2])
p = json.load(open(d + "/plan/plan.json"))
assert [s["name"] for s in p["stages"]] == ["pretraining", "switch-training", "deployment"], p["stages"]
assert p["executable"] == exe and p["commit"] and p["schema_hash"]
for s in p["stages"]:
    assert s["resources"]["cpus_per_task"] >= 1 and s["resources"]["memory_mb"] > 0 and s["resources"]["time_limit_minutes"] > 0
    for j in json.load(open(d + "/plan/" + s["jobs_file"])):
        assert j["argv"][:2] == [exe, "run"] and j["out"].startswith(d + "/"), j
        assert "--unless-complete" in j["argv"]
dep = json.load(open(d + "/plan/deployment.jobs.json"))
assert any(n.endswith("hlp.tdp") for j in dep for n in j["needs"]), "no deployment needs the trained switch"
PY
set +e; out=$(run_t 30 "$TDSWITCH" sweep collect "$P" 2>&1); rc=$?; set -e
[ $rc -ne 0 ] && grep -q "5 of 5 jobs are not done" <<<"$out" && grep -q "pretraining/0" <<<"$out" \
  || fail "collect of an unrun plan: $out"
grep -q "0 done, 0 running, 0 failed, 5 missing" <<<"$(run_t 60 "$TDSWITCH" sweep status "$P")" || fail "status before"
run_t 300 "$TDSWITCH" sweep run "$P" --jobs 2 --quiet
grep -q "5 done, 0 running, 0 failed, 0 missing" <<<"$(run_t 60 "$TDSWITCH" sweep status "$P")" || fail "status after"
# Two collects at once: one waits for the other's lock; the report is whole.
run_t 120 "$TDSWITCH" sweep collect "$P" --quiet & c1=$!
run_t 120 "$TDSWITCH" sweep collect "$P" --quiet & c2=$!
wait $c1 || fail "first collect"; wait $c2 || fail "second collect"
run_t 300 "$TDSWITCH" evaluate --out "$L" "${ARGS[@]}"
while IFS= read -r f; do cmp -s "$P/$f" "$L/$f" || fail "$f differs"; done \
  < <(cd "$L" && find . \( -name episodes.csv -o -name '*.tdp' \) -not -path '*/checkpoints/*')
diff <(grep -v '^Wall time' "$P/cross_evaluation.md") <(grep -v '^Wall time' "$L/cross_evaluation.md") || fail "tables differ"
echo "sweep run + collect = evaluate --out"

# Hand-edited plans: refused naming the file and field; nothing written.
refused() {  # refused WHAT DIR: sweep run DIR must fail naming WHAT, and change no run
  local what=$1 dir=$2 before
  before=$(ls -lR --time-style=full-iso "$dir/plan/state" | md5sum)
  set +e; out=$(run_t 30 "$TDSWITCH" sweep run "$dir" --quiet 2>&1); rc=$?; set -e
  [ $rc -eq 2 ] || fail "$what: exit $rc: $out"
  grep -q -- "$what" <<<"$out" || fail "message does not name '$what': $out"
  echo "refused: $out"
  [ "$(ls -lR --time-style=full-iso "$dir/plan/state" | md5sum)" = "$before" ] || fail "$what: a job ran"
}
edited() { rm -rf "$WORK/e"; cp -a "$P" "$WORK/e"; sed -i "s#$P#$WORK/e#g" "$WORK/e"/plan/*.json; }
edited; rm "$WORK/e/plan/switch-training.jobs.json"; refused "switch-training.jobs.json' is missing" "$WORK/e"
edited; echo '[{"argv": [' > "$WORK/e/plan/deployment.jobs.json"; refused "deployment.jobs.json' does not parse" "$WORK/e"
edited; sed -i 's#"run",#"rm",#' "$WORK/e/plan/deployment.jobs.json"; refused "field argv: not a \`tdswitch run\`" "$WORK/e"
edited; sed -i 's#"commit": "[^"]*"#"commit": "0123abc"#' "$WORK/e/plan/plan.json"; refused "field commit" "$WORK/e"
run_t 120 "$TDSWITCH" sweep run "$WORK/e" --force --quiet || fail "--force did not accept another build's plan"
edited; sed -i 's#"schema_hash": "[^"]*"#"schema_hash": "ffff"#' "$WORK/e/plan/plan.json"; refused "field schema_hash" "$WORK/e"
set +e; out=$(cd "$WORK" && run_t 30 "$TDSWITCH" sweep submit plan --slurm 2>&1); rc=$?; set -e
[ $rc -eq 2 ] && grep -q "relative path" <<<"$out" || fail "submit of a relative folder: $out"

# One LLP (`evaluate --llp`): the plan is its deployments; sweep run + collect = evaluate --out.
ONE=(--llp "$P/pretrain/seed3/policies/llp.tdp" --hlp "$P/switch-train/llp3-seed1/policies/hlp.tdp" --seeds 1,2
     --modes learned,off --episodes 300 --set switch.calibration_episodes=20 --quiet)
grep -q "wrote the plan of 6 jobs in 3 stages" <<<"$(run_t 60 "$TDSWITCH" evaluate --plan "$WORK/p1" "${ONE[@]}")" \
  || fail "one-LLP plan: $(ls "$WORK/p1/plan" 2>&1)"
[ ! -e "$WORK/p1/runs" ] || fail "one-LLP --plan ran something"
run_t 300 "$TDSWITCH" sweep run "$WORK/p1" --jobs 2 --quiet
run_t 60 "$TDSWITCH" sweep collect "$WORK/p1" --quiet
run_t 300 "$TDSWITCH" evaluate --out "$WORK/l1" "${ONE[@]}"
[ -s "$WORK/l1/plan/plan.json" ] || fail "evaluate --llp --out did not run through a plan"
for f in evaluation.md evaluation.json; do cmp -s "$WORK/p1/$f" "$WORK/l1/$f" || fail "one LLP: $f differs"; done
while IFS= read -r f; do cmp -s "$WORK/p1/$f" "$WORK/l1/$f" || fail "one LLP: $f differs"; done \
  < <(cd "$WORK/l1" && find . -name episodes.csv)
echo "one LLP: sweep run + collect = evaluate --out ($(cd "$WORK/l1" && find . -name episodes.csv | wc -l) runs)"
set +e; out=$(run_t 30 "$TDSWITCH" evaluate --plan "$WORK/x" --llp "$P/pretrain/seed3/policies/llp.tdp" --quiet 2>&1); rc=$?; set -e
[ $rc -eq 2 ] && grep -q "mode 'learned' needs at least one --hlp" <<<"$out" && [ ! -e "$WORK/x/plan/plan.json" ] \
  || fail "a one-LLP plan of learned without --hlp: $out"
echo "sweep plans: ok"
