#!/usr/bin/env bash
# `tdswitch reproduce --quick`: the whole plan of both games on a reduced budget.
# - every section of report.md is there, every number of report.json is finite, the figures exist;
# - the learned-switch variants `learned, TD-only` and `learned, paper` are trained on the same LLP
#   with their overlays and judged beside `learned`;
# - one table cell (LLP 6, hard, threshold, seed 11) equals the same runs made command by command;
# - a reproduction killed (SIGKILL) at a random moment and restarted writes the same report.json
#   (timing aside) and report.md (its timing section aside) as the uninterrupted one.
source "$(dirname "$0")/common.sh"
# Bad arguments: one line naming what was wrong, exit 2, nothing run.
for bad in "--seeds 0" "--jobs 0"; do
  set +e; out=$(run_t 30 "$TDSWITCH" reproduce --out "$WORK/bad" $bad 2>&1); rc=$?; set -e
  [ $rc -eq 2 ] || fail "reproduce $bad: exit $rc, expected 2 ($out)"
  grep -q -- "${bad% *}" <<<"$out" || fail "reproduce $bad: the message does not name ${bad% *}: $out"
done
start=$(date +%s%N)
run_t 300 "$TDSWITCH" reproduce --out "$WORK/a" --quick --quiet
quick_ms=$(( ($(date +%s%N) - start) / 1000000 ))
echo "quick reproduction: $(( quick_ms / 1000 )) s"
for f in report.md report.json figures/pretrain.png figures/fig4.png figures/fig5.png figures/fig6.png figures/fig7.png \
         hallway/cross_evaluation.json territory/cross_evaluation.json; do
  [ -s "$WORK/a/$f" ] || fail "reproduce did not write $f"
done
for section in "## Hallway: pretraining" "## Hallway: switch training" "### fig6" "### hard" "### random500" \
               "### every300" "### Over every schedule" "## Hallway: per change, beside the paper" "**Where ours differ.**" \
               "## Territory: pretraining" "## Territory: the Fig. 7 protocol" "## Territory: deployment" \
               "## Wall time and machine"; do
  grep -qF -- "$section" "$WORK/a/report.md" || fail "report.md has no '$section'"
done
# The variants' rows: in each hallway deployment table (4 schedules and over every schedule) and
# as columns of the per-LLP table.
for name in "learned, TD-only" "learned, paper"; do
  [ "$(grep -c "^| $name |" "$WORK/a/report.md")" -eq 5 ] || fail "report.md lacks '$name' in a hallway deployment table"
  grep -q "^| LLP | learned |.* $name |" "$WORK/a/report.md" || fail "the per-LLP table has no '$name' column"
done
grep -qF "| llp6, TD-only |" "$WORK/a/report.md" || fail "report.md lacks the TD-only switch training"
# The variant's overlay reached its runs (configs, embedded), the default's did not.
input_of() { sed -n '/^switch:/,/^[a-z]/s/^  input: //p' "$WORK/a/hallway/$1/config.yaml"; }
[ "$(input_of switch-train/llp6-seed1)" = outcome ] || fail "the default switch training is not switch.input=outcome"
[ "$(input_of switch-train/llp6-seed1-TD-only)" = level ] || fail "the TD-only switch training is not switch.input=level"
[ "$(input_of runs/llp6/hard/learned-paper-st1-seed11)" = level ] || fail "the paper switch's deployment lacks its overlay"
grep -q "nan\|inf" "$WORK/a/report.md" && fail "report.md has a nan or inf: $(grep -n 'nan\|inf' "$WORK/a/report.md" | head -3)"
python3 - "$WORK/a/report.json" <<'PY' || fail "report.json: a missing or non-finite number"
import json, math, sys
r = json.load(open(sys.argv[1]))
def walk(v, path):
    if isinstance(v, float):
        assert math.isfinite(v), path
    elif isinstance(v, dict):
        for k, x in v.items(): walk(x, f"{path}.{k}")
    elif isinstance(v, list):
        for i, x in enumerate(v): walk(x, f"{path}[{i}]")
walk(r, "report")
h, t = r["hallway"], r["territory"]
for mode in ["learned", "learned, TD-only", "learned, paper", "off", "on", "threshold", "scaled-threshold", "cusum",
             "page-hinkley", "adwin"]:
    for sc in ["fig6", "hard", "random500", "every300"]:
        s = h["deploy"]["schedules_summary"][sc][mode]["success"]
        assert s["n"] >= 1 and math.isfinite(s["mean"]), (sc, mode)
# The learned-switch variants: their own switch training on the one LLP, judged like `learned`.
assert [v["name"] for v in r["plan"]["hallway_variants"]] == ["TD-only", "paper"]
assert len(h["pretrain"]["runs"]) == 1, "a variant pretrained its own LLP"
assert sorted(x["run"] for x in h["switch_train"]["runs"]) == ["llp6-seed1", "llp6-seed1-TD-only", "llp6-seed1-paper"]
for v in ["TD-only", "paper"]:
    assert h["switch_train"]["variants"][v]["success"]["n"] == 1, v
    assert h["deploy"]["per_llp"]["6"]["learned, " + v]["runs"] == 4, v
    assert h["deploy"]["overall"]["learned, " + v]["segments"]["segments"] >= 4, v
assert all(b["label"] in {x["label"] for x in h["deploy"]["runs"]} for b in h["deploy"]["bad_segments"])
assert h["pretrain"]["runs"][0]["curve"], "no greedy learning curve"
assert h["per_change"]["fig6"] and h["per_change"]["hard"], "no per-change table"
assert h["per_change"]["pooled"]["td_std_spike"]["n"] >= 1
for mode in ["learned", "on", "off", "oracle", "oracle_matched"]:
    m = t["fig7"]["modes"][mode]["abs_td_mean"]
    assert m["n"] >= 1 and m["mean"] > 0, mode
    assert mode.startswith("oracle") or t["deploy"]["modes"][mode]["td_std"]["n"] >= 1, mode
# The matched oracle learns the learned run's own budget: round(1000 f) episodes after each change.
for row in t["fig7"]["runs"]:
    span = row["matched_oracle_span"]
    assert span == round(1000 * row["learned"]["learning_fraction"]), row
    assert abs(row["oracle_matched"]["learning_fraction"] - span / 1000) < 1e-9, row
    assert set(row["criteria"]) == {"within_1_percent_of_matched_oracle", "std_at_most_off", "learning_at_most_65_percent", "all"}
assert t["fig7"]["criteria"]["runs"] == len(t["fig7"]["runs"]) >= 1
assert [p["phase"] for p in r["timing"]["phases"]] == ["pretraining", "switch training", "deployment"]
PY
# One cell, command by command: pretrain LLP 6 and deploy the threshold rule on `hard`, seed 11.
mapfile -t sets < <(python3 -c 'import json,sys; print("\n".join(json.load(open(sys.argv[1]))["plan"]["quick_sets"]["hallway"]))' "$WORK/a/report.json")
setargs=(); for s in "${sets[@]}"; do setargs+=(--set "$s"); done
run_t 120 "$TDSWITCH" run hallway-pretrain --out "$WORK/pre6" --seed 6 "${setargs[@]}" --quiet
run_t 60 "$TDSWITCH" run hallway-deploy --out "$WORK/dep" --seed 11 --llp "$WORK/pre6/policies/llp.tdp" "${setargs[@]}" \
    --set switch.mode=threshold --set env.schedule=hard --set env.seed=0 --set deploy.episodes=2000 --quiet
python3 - "$WORK/a/report.json" "$WORK/dep/summary.json" <<'PY' || fail "the report's cell differs from the same runs made by hand"
import json, sys
r = json.load(open(sys.argv[1])); d = json.load(open(sys.argv[2]))
cell = [x for x in r["hallway"]["deploy"]["runs"]
        if x["llp"] == 6 and x["schedule"] == "hard" and x["label"] == "threshold" and x["seed"] == 11]
assert len(cell) == 1, cell
print("report", cell[0]["success"], cell[0]["learning_episodes"], "by hand", d["team"]["success_overall"], d["team"]["learning_episodes"])
assert cell[0]["success"] == d["team"]["success_overall"]
assert cell[0]["learning_episodes"] == d["team"]["learning_episodes"]
PY
# Resume: killed at a random moment (between 10 % and 80 % of the uninterrupted time), restarted. If
# the kill came after the end (a faster machine now), try again sooner.
for attempt in 1 2 3 4; do
  rm -rf "$WORK/b"
  "$TDSWITCH" reproduce --out "$WORK/b" --quick --quiet --no-figures &
  pid=$!
  wait_ms=$(( quick_ms * (10 + RANDOM % 71) / 100 / attempt ))
  sleep "$(( wait_ms / 1000 )).$(printf %03d $(( wait_ms % 1000 )))"
  kill -KILL $pid 2>/dev/null || true
  wait $pid 2>/dev/null || true
  [ -e "$WORK/b/report.json" ] || break
  echo "attempt $attempt: the kill after $wait_ms ms came after the end; again"
done
[ ! -e "$WORK/b/report.json" ] || fail "could not kill the reproduction before its end"
echo "killed after $wait_ms ms with $(find "$WORK/b" -name complete | wc -l) runs complete"
run_t 300 "$TDSWITCH" reproduce --out "$WORK/b" --quick --quiet --no-figures
strip='import json,sys; r=json.load(open(sys.argv[1])); r.pop("timing"); print(json.dumps(r, indent=1, sort_keys=True))'
diff <(python3 -c "$strip" "$WORK/a/report.json") <(python3 -c "$strip" "$WORK/b/report.json") >&2 \
  || fail "report.json after an interrupt differs from the uninterrupted one"
diff <(sed '/^## Wall time and machine/,$d' "$WORK/a/report.md") <(sed '/^## Wall time and machine/,$d' "$WORK/b/report.md") >&2 \
  || fail "report.md after an interrupt differs from the uninterrupted one"
echo "reproduce: ok ($(( ($(date +%s%N) - start) / 1000000000 )) s)"
