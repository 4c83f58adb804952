#!/bin/bash
# Test of tdswitch-plot (python/tdswitch/plots/run.py): plots a synthetic run and checks the error cases.
# Usage: test_plot_run.sh [PATH_TO_tdswitch-plot]   (default: build/bin/tdswitch-plot)
set -euo pipefail

plot="${1:-$(dirname "$0")/../build/bin/tdswitch-plot}"
[[ -x "$plot" ]] || { echo "FAIL: $plot is not an executable file" >&2; exit 1; }

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }

header="episode,agent,learning_on,td_mean,td_std,td_count,return,steps,outcome,success,success_ratio"

# Hallway run: 2 agents, 600 episodes, environment change at 301, learning on for a while after it.
/usr/bin/python3 - "$tmp/hallway" "$header" <<'EOF'
import math, os, random, sys
d, header = sys.argv[1], sys.argv[2]
os.makedirs(d)
rng = random.Random(7)
with open(os.path.join(d, "episodes.csv"), "w") as f:
    f.write(header + ",mass,friction,hlp_output,hlp_reward\n")
    window = {"diana": [], "sharon": []}
    for ep in range(1, 601):
        mass, friction = (1, 0.1) if ep <= 300 else (3, 0.5)
        since = ep - 301
        for agent in ("sharon", "diana"):
            on = 0 <= since < 25 or (since >= 25 and rng.random() < 0.02) or ep <= 5
            shock = math.exp(-since / 15.0) if since >= 0 else 0.0
            std = 0.2 + 1.8 * shock + rng.gauss(0, 0.03)
            mean = -0.8 * shock + rng.gauss(0, 0.02)
            ok = rng.random() > 0.9 * shock
            w = window[agent]; w.append(ok); del w[:-100]
            f.write("%d,%s,%d,%.5f,%.5f,%d,%.3f,%d,%s,%d,%.4f,%g,%g,%.4f,%.4f\n" % (
                ep, agent, on, mean, abs(std), 3000, -10 * shock, 3000,
                "success" if ok else "timeout", ok, sum(w) / len(w), mass, friction,
                0.5 + 0.4 * shock, -shock))
EOF

# Territory run: different environment columns, outcome invader_win/defender_win.
/usr/bin/python3 - "$tmp/territory" "$header" <<'EOF'
import os, random, sys
d, header = sys.argv[1], sys.argv[2]
os.makedirs(d)
rng = random.Random(3)
with open(os.path.join(d, "episodes.csv"), "w") as f:
    f.write(header + ",v_invader,v_defender,l_invader,l_defender,hlp_output,hlp_reward\n")
    for ep in range(1, 401):
        vi = 1.0 if ep <= 200 else 1.5
        for agent in ("invader", "defender"):
            out = "invader_win" if rng.random() < (0.5 if ep <= 200 else 0.7) else "defender_win"
            win = (out == "invader_win") == (agent == "invader")
            f.write("%d,%s,%d,%.4f,%.4f,500,0,500,%s,%d,0.5,%g,1,0.1,0.1,0.5,0\n" % (
                ep, agent, int(rng.random() < 0.1), rng.gauss(0, 0.1), abs(rng.gauss(0.3, 0.05)),
                out, win, vi))
EOF

check_png() {  # file
  local f="$1" size magic
  if [[ ! -f "$f" ]]; then fail "$f was not written"; return; fi
  size=$(stat -c %s "$f")
  (( size > 10240 )) || fail "$f is only $size bytes"
  magic=$(head -c 8 "$f" | od -An -tx1 | tr -d ' \n')
  [[ "$magic" == "89504e470d0a1a0a" ]] || fail "$f does not start with the PNG signature ($magic)"
}

# Default agent, default output.
"$plot" "$tmp/hallway" >/dev/null || fail "plot of the hallway run exited with $?"
check_png "$tmp/hallway/plot.png"
# Explicit agent, output and title.
"$plot" "$tmp/hallway" --agent diana --out "$tmp/diana.png" --title "synthetic" >/dev/null \
  || fail "plot --agent diana exited with $?"
check_png "$tmp/diana.png"
# All agents.
"$plot" "$tmp/hallway" --agent all >/dev/null || fail "plot --agent all exited with $?"
check_png "$tmp/hallway/plot_sharon.png"
check_png "$tmp/hallway/plot_diana.png"
# Territory run.
"$plot" "$tmp/territory" --agent invader >/dev/null || fail "plot of the territory run exited with $?"
check_png "$tmp/territory/plot.png"

# Error cases: exit code 2, exactly one line on stderr starting with "plot_run: ".
expect_error() {  # description, expected substring, command...
  local what="$1" want="$2" rc=0 err
  shift 2
  "$@" >/dev/null 2>"$tmp/stderr" || rc=$?
  err="$(cat "$tmp/stderr")"
  if (( rc != 2 )); then fail "$what: exit code $rc, expected 2 (stderr: $err)"; return; fi
  if [[ "$(wc -l <"$tmp/stderr")" -ne 1 ]]; then fail "$what: stderr is not one line: $err"; return; fi
  [[ "$err" == "plot_run: "* ]] || fail "$what: stderr does not start with 'plot_run: ': $err"
  [[ "$err" == *"$want"* ]] || fail "$what: stderr does not mention '$want': $err"
}

mkdir "$tmp/nocsv" "$tmp/empty" "$tmp/headeronly" "$tmp/missingcols"
: >"$tmp/empty/episodes.csv"
echo "$header,mass,friction,hlp_output,hlp_reward" >"$tmp/headeronly/episodes.csv"
printf 'episode,agent,learning_on,td_mean,success_ratio,mass,hlp_output\n1,diana,0,0.1,1,1,0.5\n' \
  >"$tmp/missingcols/episodes.csv"

expect_error "missing episodes.csv" "episodes.csv" "$plot" "$tmp/nocsv"
expect_error "missing run dir" "episodes.csv" "$plot" "$tmp/does-not-exist"
expect_error "empty file" "empty" "$plot" "$tmp/empty"
expect_error "header only" "empty" "$plot" "$tmp/headeronly"
expect_error "missing columns" "td_std, outcome" "$plot" "$tmp/missingcols"
expect_error "unknown agent" "sharon, diana" "$plot" "$tmp/hallway" --agent nobody
expect_error "unknown agent names it" "nobody" "$plot" "$tmp/hallway" --agent nobody
expect_error "no arguments" "plot_run" "$plot"

if (( failures > 0 )); then
  echo "test_plot_run: $failures failure(s)" >&2
  exit 1
fi
echo "test_plot_run: all checks passed"
