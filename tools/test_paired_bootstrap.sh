#!/bin/bash
# Test of tdswitch-bootstrap (python/tdswitch/bootstrap.py) on synthetic cross-evaluations:
# - A = B + 0.01 in every run: the difference and both ends of its interval are +0.0100;
# - a difference on one LLP only: the interval holds 0 and the observed value, and is not a point;
# - the same mode in two folders; collapses per switch seed;
# - an unknown mode and a missing folder are refused by name.
set -euo pipefail
tool="${1:-$(dirname "$0")/../build/bin/tdswitch-bootstrap}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }

/usr/bin/python3 - "$tmp" <<'PY'
import json, os, sys
root = sys.argv[1]
def write(name, shift, only_llp=None, collapses=0):
    runs = []
    for llp in (6, 7, 8):
        for seed in (11, 12):
            for sched in ("hard", "every300"):
                base = 0.9 + 0.01 * llp - 0.02 * seed / 11
                runs.append({"label": "rule", "llp": llp, "seed": seed, "schedule": sched, "success": base,
                             "segments": {"collapses": 0}})
                for st in (1, 2, 3):
                    d = shift if only_llp in (None, llp) else 0.0
                    runs.append({"label": f"learned-st{st}", "llp": llp, "seed": seed, "schedule": sched,
                                 "success": base + d + 0.001 * (st - 2),
                                 "segments": {"collapses": collapses if st == 1 else 0}})
    os.makedirs(f"{root}/{name}")
    json.dump({"schedules": ["hard", "every300"], "runs": runs}, open(f"{root}/{name}/cross_evaluation.json", "w"))
write("uniform", 0.01)
write("one", 0.03, only_llp=7, collapses=1)
PY

out=$("$tool" "$tmp/uniform" learned rule)
echo "$out"
grep -q "success hard/every300 *+0.0100  95 % \[+0.0100, +0.0100\]" <<<"$out" || fail "a uniform +0.01 is not +0.0100 with a point interval"
grep -q "6 (LLP, seed) blocks" <<<"$out" || fail "not 6 blocks"

out=$("$tool" "$tmp/one" learned rule)
echo "$out"
line=$(grep "success hard/every300" <<<"$out")
/usr/bin/python3 - "$line" <<'PY' || fail "the interval of a one-LLP difference is wrong: $line"
import re, sys
obs, lo, hi = map(float, re.findall(r"[+-]\d\.\d{4}", sys.argv[1]))
assert abs(obs - 0.01) < 1e-9, obs          # 0.03 on one LLP of three
assert lo <= 1e-9 and hi >= 0.02 - 1e-9 and lo < obs < hi, (lo, hi)  # resamples hold 0 to 6 of the 2 LLP-7 blocks
PY
grep -q "collapsed segments (a learned mode: per switch seed) +4.00  95 % \[+4.00, +4.00\]" <<<"$out" ||
  fail "6 blocks x 2 schedules x 1 collapse (one switch seed of 3) is not +4.00"

out=$("$tool" "$tmp/one" learned --against "$tmp/uniform")
grep -q "success hard/every300 *-0.0000\|success hard/every300 *+0.0000" <<<"$out" || fail "one against uniform is not 0: $out"

if "$tool" "$tmp/uniform" learnedx rule 2>"$tmp/err"; then fail "an unknown mode was accepted"; fi
grep -q "no runs of mode 'learnedx'.*learned, rule" "$tmp/err" || fail "the refusal does not name the mode and the ones there: $(cat "$tmp/err")"
if "$tool" "$tmp/absent" learned rule 2>"$tmp/err"; then fail "a missing folder was accepted"; fi
grep -q "cannot read $tmp/absent/cross_evaluation.json" "$tmp/err" || fail "the refusal does not name the file"

[[ $failures -eq 0 ]] && echo "OK: paired bootstrap" || exit 1
