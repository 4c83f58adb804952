#!/usr/bin/env bash
# The territory learns: after 20,000 self-play episodes each trained side beats its scripted
# opponent clearly more often than the untrained policy does (the invader against a pure-pursuit
# defender, the defender against a straight-to-goal invader; 200 greedy episodes each).
source "$(dirname "$0")/common.sh"
run_t 300 "$TDSWITCH" run territory-pretrain --out "$WORK/pre" --episodes 20000 --quiet
python3 - "$WORK/pre/summary.json" <<'PY' || fail "territory learning broke (see $WORK/pre/summary.json)"
import json, sys
s = json.load(open(sys.argv[1]))["scripted_evaluation"]
inv, dfd = s["invader_vs_pure_pursuit_defender"], s["defender_vs_straight_to_goal_invader"]
print("invader vs pure pursuit:", inv, " defender vs straight-to-goal:", dfd)
assert inv["untrained"] < 0.08 and dfd["untrained"] < 0.08, "the untrained baseline moved"
assert inv["trained"] >= inv["untrained"] + 0.06, "the invader did not learn"
assert dfd["trained"] >= dfd["untrained"] + 0.05, "the defender did not learn"
PY
