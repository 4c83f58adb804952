#!/bin/bash
# Test of tdswitch-one-switch (python/tdswitch/one_switch.py) on a synthetic cross-evaluation with
# hand-computed figures: two LLPs, two deployment seeds, three switch seeds of `learned`, and
# `off`, `on` and a rule. LLP 6: switch seeds averaging 0.90, 0.95 and 0.97 (spread 0.07), `off`
# never fails with seed 11; LLP 7: spread 0.01, `on` below `off` in both segments with seed 12.
set -euo pipefail
tool="${1:-$(dirname "$0")/../build/bin/tdswitch-one-switch}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }

/usr/bin/python3 - "$tmp" <<'PY'
import json, os, sys
root = sys.argv[1]
runs = []
def add(label, llp, seed, success, learning, segments):
    out = f"runs/llp{llp}/hard/{label}-seed{seed}"
    os.makedirs(f"{root}/{out}")
    changes = [{"agents": {"a": {"segment_success": s}, "b": {"segment_success": min(1.0, s + 0.01)}}} for s in segments]
    json.dump({"team": {"episodes": 1000}, "changes": changes}, open(f"{root}/{out}/summary.json", "w"))
    runs.append({"label": label, "llp": llp, "seed": seed, "schedule": "hard", "success": success,
                 "learning_episodes": learning, "out": out})
means = {6: {1: 0.90, 2: 0.95, 3: 0.97}, 7: {1: 0.95, 2: 0.96, 3: 0.955}}
for llp in (6, 7):
    for seed in (11, 12):
        for st in (1, 2, 3):
            # +-0.01 around the seed's mean over the two deployment seeds
            add(f"learned-st{st}", llp, seed, means[llp][st] + (0.01 if seed == 11 else -0.01), 10 * st + seed,
                [0.9, 0.9])
        calm = llp == 6 and seed == 11
        hurt = llp == 7 and seed == 12
        add("off", llp, seed, 1.0 if calm else 0.8, 0, [1.0, 1.0] if calm else [0.8, 0.9])
        add("on", llp, seed, 0.7 if hurt else 0.85, 1000, [0.7, 0.85] if hurt else [0.75, 1.0])
        add("rule", llp, seed, 0.93, 50 + seed, [0.9, 0.9])
json.dump({"schedules": ["hard"], "runs": runs}, open(f"{root}/cross_evaluation.json", "w"))
PY

"$tool" "$tmp" | tee "$tmp/table.md"
"$tool" "$tmp" --json > "$tmp/figs.json"
/usr/bin/python3 - "$tmp/figs.json" <<'PY' || fail "the figures differ from the hand-computed ones"
import json, sys
f = json.load(open(sys.argv[1]))["hard"]
close = lambda a, b: abs(a - b) < 1e-9
l, r, off = f["learned"], f["rule"], f["off"]
assert close(l["spread_max"], 0.07) and close(l["spread_median"], 0.04) and l["spread_llps_over_0.05"] == 1, l
assert r["spread_median"] is None and r["switch_seeds"] == 1, r
# calm: LLP 6, seed 11 only; learned there: 21, 31, 41 of 1000 episodes
assert l["calm_runs"] == 3 and close(l["calm_learning_mean"], 0.031) and close(l["calm_learning_max"], 0.041), l
assert r["calm_runs"] == 1 and close(r["calm_learning_mean"], 0.061), r
# hurt: LLP 7, seed 12 (on 0.7, 0.85 against off 0.8, 0.9); learned there 0.94, 0.95, 0.945 against off 0.8
assert l["hurt_runs"] == 3 and l["hurt_llps"] == 1, l
assert close(l["hurt_vs_off_mean"], 0.145) and close(l["hurt_vs_off_worst"], 0.14), l
assert close(r["hurt_vs_off_mean"], 0.13) and close(off["hurt_vs_off_mean"], 0.0), (r, off)
PY
grep -q "| hard | learned | 0.040, 0.070 (1/2) | 3.10 %, 4.10 % (3) | +0.1450, +0.1400 (3, 1) |" "$tmp/table.md" ||
  fail "the Markdown row of learned differs"

# No `on` runs: refused by name.
/usr/bin/python3 - "$tmp/cross_evaluation.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
r["runs"] = [x for x in r["runs"] if x["label"] != "on"]
json.dump(r, open(sys.argv[1], "w"))
PY
set +e; out=$("$tool" "$tmp" 2>&1); rc=$?; set -e
[ $rc -ne 0 ] && grep -q "no 'on' runs" <<<"$out" || fail "an evaluation without 'on' was not refused by name: $out"
set +e; out=$("$tool" "$tmp/missing" 2>&1); rc=$?; set -e
[ $rc -ne 0 ] && grep -q "cannot read $tmp/missing/cross_evaluation.json" <<<"$out" || fail "a missing folder: $out"

[ $failures -eq 0 ] && echo "OK: one-switch figures equal the hand-computed ones; bad folders refused by name"
exit $failures
