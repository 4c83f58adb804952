#!/bin/bash
# Test of tdswitch-plot-fig7 (python/tdswitch/plots/fig7.py, with plots/common.py): draws Fig. 7 from
# two synthetic territory runs, and each bad input is one line naming it, exit 2.
# Usage: test_plot_fig7.sh PATH_TO_tdswitch-plot-fig7
set -euo pipefail
plot="$1"
[[ -x "$plot" ]] || { echo "FAIL: $plot is not an executable file" >&2; exit 1; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

for run in learned off; do
  /usr/bin/python3 - "$tmp/$run" "$run" <<'PY'
import os, random, sys
d, run = sys.argv[1], sys.argv[2]
os.makedirs(d)
rng = random.Random(5)
with open(os.path.join(d, "episodes.csv"), "w") as f:
    f.write("episode,agent,learning_on,td_mean,td_std,td_count,return,steps,outcome,success,success_ratio,"
            "v_invader,v_defender,hlp_output,hlp_reward\n")
    for ep in range(1, 301):
        vi = 1.0 if ep <= 150 else 1.5
        for agent in ("invader", "defender"):
            on = int(run == "learned" and 150 < ep < 180)
            f.write("%d,%s,%d,%.4f,%.4f,200,0,200,defender_win,1,0.5,%g,1,0.5,0\n"
                    % (ep, agent, on, rng.gauss(0, 0.1), abs(rng.gauss(0.3, 0.05)), vi))
PY
done

out=$("$plot" "$tmp/learned" "$tmp/off" --smooth 10)
[[ "$out" == "$tmp/learned/fig7.png" ]] || fail "printed '$out', not the default output path"
[[ -s "$tmp/learned/fig7.png" ]] || fail "no fig7.png"
[[ "$(head -c 8 "$tmp/learned/fig7.png" | od -An -tx1 | tr -d ' \n')" == "89504e470d0a1a0a" ]] || fail "fig7.png is not a PNG"
"$plot" "$tmp/learned" "$tmp/off" --agent invader --out "$tmp/inv.png" > /dev/null
[[ -s "$tmp/inv.png" ]] || fail "--out not written"

expect_error() {  # what-it-must-name, args...
  local want=$1; shift
  set +e; err=$("$plot" "$@" 2>&1 >/dev/null); rc=$?; set -e
  [[ $rc -eq 2 ]] || fail "$*: exit $rc, expected 2"
  [[ $(printf '%s\n' "$err" | wc -l) -eq 1 && "$err" == plot_fig7:*"$want"* ]] || fail "$*: '$err' does not name '$want'"
}
expect_error "no episodes.csv in $tmp/none" "$tmp/none" "$tmp/off"
expect_error "no rows for agent 'nobody'" "$tmp/learned" "$tmp/off" --agent nobody
expect_error "--smooth must be at least 1" "$tmp/learned" "$tmp/off" --smooth 0
printf 'episode,agent\n1,defender\n' > "$tmp/bad.csv"; mkdir "$tmp/bad"; mv "$tmp/bad.csv" "$tmp/bad/episodes.csv"
expect_error "no column td_std" "$tmp/bad" "$tmp/off"
sed -i '3s/^1,defender,0,[^,]*/1,defender,0,oops/' "$tmp/off/episodes.csv"
expect_error "episodes.csv:3" "$tmp/learned" "$tmp/off"
echo "OK: plot_fig7"
