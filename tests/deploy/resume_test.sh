# Resume and respawn of a lockstep deployment (issue 15). $1 picks the case:
#   launcher   the launcher and its children killed with -9 (the whole process group) at a random
#              moment; `tdswitch-launch --resume OUT` completes the run
#   controller one controller killed with -9; the launch fails (exit 1) naming it, --resume
#              completes it
#   respawn    --respawn: one controller killed with -9; the launcher restarts the deployment from
#              the newest common checkpoint ("respawning every node") and the launch completes
#              (exit 0)
#   (in both, the controller's pid must be listed, and a run that completed before the kill
#   landed is tried again, earlier, up to 3 times: never a pass)
#   respawn_limit  --respawn --max-respawns 1: the controller killed twice; the launch gives up
#              (exit 1) naming the limit, and --resume completes it
# Each time episodes.csv and the policy files are byte-identical to an uninterrupted twin (in
# process, which deploy.equivalence shows equal to lockstep; respawn: also a lockstep launch). The
# moment is drawn from FAILURE_SEED (printed).
source "$(dirname "$0")/common.sh"
case_name=${1:?usage: resume_test.sh launcher|controller|respawn|respawn_limit}
seed=${FAILURE_SEED:-$(( $(date +%s%N) % 1000 ))}
echo "FAILURE_SEED=$seed"
RANDOM=$seed
make_policies hallway
args=(--episodes 30 --seed 7 --llp "$LLP" --hlp "$HLP" --quiet)
launch=("$TDSWITCH_BIN/tdswitch-launch" hallway-deploy "${args[@]}" --pace lockstep --checkpoint-every 5)
timeout 120 "$TDSWITCH_BIN/tdswitch" run hallway-deploy --out "$T/twin" "${args[@]}"

same_as_twin() {  # $1: the run's folder
  cmp "$T/twin/episodes.csv" "$1/episodes.csv" || fail "episodes.csv differs from the twin's"
  for f in "$T"/twin/policies/*.tdp; do
    cmp "$f" "$1/policies/$(basename "$f")" || fail "policies/$(basename "$f") differs from the twin's"
  done
  grep -q '"status": "complete"' "$1/run.json" || fail "run.json does not say complete"
}
pid_of() { awk -v r="$2" '$1 == r { print $2 }' "$1/logs/pids.txt"; }
# Waits until the run in $1 has played a random 1-$2 (default 27) of its 30 episodes, then a random
# part of an episode (~0.1-0.2 s here): the moment is drawn in the run's progress, whatever the
# machine's speed.
random_moment() {
  local episodes=$(( 1 + RANDOM % ${2:-27} ))
  for _ in $(seq 1200); do
    [ -f "$1/episodes.csv" ] && [ "$(rows "$1/episodes.csv")" -gt $(( 2 * episodes )) ] && break
    sleep 0.05
  done
  [ -f "$1/logs/pids.txt" ] || fail "the launch did not start"
  sleep "0.0$(( RANDOM % 10 ))"
  echo "killing after $(( $(rows "$1/episodes.csv") / 2 )) episodes (drawn: $episodes)"
}
wait_rc() {
  set +e
  wait "$1"
  rc=$?
  set -e
}
# Until every pid of $1/logs/pids.txt is gone, at most 5 s.
all_gone() {
  for _ in $(seq 250); do
    local alive=0
    while read -r _ pid; do [ -d "/proc/$pid" ] && [ "$(awk '{ print $3 }' "/proc/$pid/stat" 2>/dev/null)" != Z ] && alive=1; done < "$1/logs/pids.txt"
    [ "$alive" -eq 0 ] && return 0
    sleep 0.02
  done
  fail "processes of $1 still running 5 s after the kill"
}
# kill -9 controller/diana of the run in $1 at a random moment (1-$2 episodes in); its pid must be
# listed (an empty pid would make the kill a silent no-op). Whether it landed, the launch tells.
kill_controller() {
  random_moment "$1" "$2"
  local pid
  pid=$(pid_of "$1" controller/diana)
  [ -n "$pid" ] || { cat "$1/logs/pids.txt" >&2; fail "no pid of controller/diana in $1/logs/pids.txt"; }
  kill -9 "$pid" 2>/dev/null || true
}
resume() {  # $1: folder
  timeout 120 "$TDSWITCH_BIN/tdswitch-launch" hallway-deploy --resume "$1" "${args[@]}" --pace lockstep --checkpoint-every 5 \
    > "$T/resume.out" 2>&1 || { cat "$T/resume.out"; tail -n 5 "$1"/logs/*.log >&2; fail "--resume failed"; }
  cat "$T/resume.out"
}

case $case_name in
launcher)
  setsid timeout 120 "${launch[@]}" --out "$T/run" --run "$RUN_PREFIX-l" > "$T/run.out" 2>&1 &
  LAUNCH=$!
  STARTED+=($LAUNCH)
  random_moment "$T/run"
  kill -9 -- "-$LAUNCH" 2>/dev/null || true  # the whole group: launcher, timeout, every node
  wait_rc "$LAUNCH"
  all_gone "$T/run"
  ls "$T"/run/checkpoints/*/ | tr '\n' ' '; echo
  resume "$T/run"
  same_as_twin "$T/run"
  echo "OK: the launcher's group killed with -9, --resume: byte-identical to the twin"
  ;;
controller)
  # A run that completes before the kill lands proves nothing: tried again (earlier) up to 3 times.
  landed=""
  for attempt in 1 2 3; do
    out="$T/run$attempt"
    timeout 120 "${launch[@]}" --out "$out" --run "$RUN_PREFIX-c$attempt" > "$T/run.out" 2>&1 &
    LAUNCH=$!
    STARTED+=($LAUNCH)
    kill_controller "$out" $(( 28 / attempt ))
    wait_rc "$LAUNCH"
    if [ "$rc" -eq 0 ]; then
      echo "attempt $attempt: the run completed before the kill landed; again, earlier"
      continue
    fi
    [ "$rc" -eq 1 ] || { cat "$T/run.out"; fail "tdswitch-launch exited $rc (expected 1: a node died)"; }
    grep -q "controller/diana" "$T/run.out" || { cat "$T/run.out"; fail "the launcher did not name controller/diana"; }
    landed=$out
    break
  done
  [ -n "$landed" ] || fail "the kill of controller/diana never landed before the run completed (3 attempts)"
  grep -h "controller/diana" "$T/run.out" | head -n 1
  resume "$landed"
  same_as_twin "$landed"
  echo "OK: controller/diana killed with -9 (attempt $attempt), the launch failed naming it, --resume: byte-identical to the twin"
  ;;
respawn)
  timeout 120 "${launch[@]}" --out "$T/lockstep" --run "$RUN_PREFIX-t" > /dev/null 2>&1 || fail "the lockstep twin failed"
  cmp "$T/twin/episodes.csv" "$T/lockstep/episodes.csv" || fail "the lockstep twin differs from the in-process one"
  landed=""
  for attempt in 1 2 3; do
    out="$T/run$attempt"
    timeout 120 "${launch[@]}" --out "$out" --run "$RUN_PREFIX-r$attempt" --respawn > "$T/run.out" 2>&1 &
    LAUNCH=$!
    STARTED+=($LAUNCH)
    kill_controller "$out" $(( 28 / attempt ))
    wait_rc "$LAUNCH"
    cat "$T/run.out"
    [ "$rc" -eq 0 ] || { tail -n 5 "$out"/logs/*.log; fail "the respawning launch exited $rc"; }
    if grep -q "respawning every node" "$T/run.out"; then
      landed=$out
      break
    fi
    echo "attempt $attempt: the kill came after the last episode, nothing was respawned; again, earlier"
  done
  [ -n "$landed" ] || fail "the kill of controller/diana never came before the last episode (3 attempts): no respawn seen"
  same_as_twin "$landed"
  for f in "$T"/lockstep/policies/*.tdp; do cmp "$f" "$landed/policies/$(basename "$f")" || fail "differs from the lockstep twin"; done
  echo "OK: --respawn after controller/diana was killed with -9 (attempt $attempt): the launch respawned and completed, byte-identical to its lockstep twin"
  ;;
respawn_limit)
  # A crash loop ends: with --max-respawns 1 a second death fails the launch, naming the limit;
  # what it saved still resumes to the twin's bytes.
  timeout 120 "${launch[@]}" --out "$T/run" --run "$RUN_PREFIX-m" --respawn --max-respawns 1 > "$T/run.out" 2>&1 &
  LAUNCH=$!
  STARTED+=($LAUNCH)
  for _ in $(seq 400); do [ -f "$T/run/episodes.csv" ] && [ "$(rows "$T/run/episodes.csv")" -gt 6 ] && break; sleep 0.05; done
  first=$(pid_of "$T/run" controller/diana)
  kill -9 "$first"
  for _ in $(seq 400); do
    second=$(pid_of "$T/run" controller/diana 2>/dev/null || true)
    [ -n "$second" ] && [ "$second" != "$first" ] && break
    sleep 0.05
  done
  [ -n "$second" ] && [ "$second" != "$first" ] || { cat "$T/run.out"; fail "no respawn within 20 s"; }
  sleep 1
  kill -9 "$second" 2>/dev/null || true
  wait_rc "$LAUNCH"
  cat "$T/run.out"
  [ "$rc" -eq 1 ] || fail "the launch exited $rc after a second death with --max-respawns 1 (expected 1)"
  grep -q "gave up after 1 respawns" "$T/run.out" || fail "the launcher did not name the respawn limit"
  resume "$T/run"
  same_as_twin "$T/run"
  echo "OK: a second death with --max-respawns 1 ends the launch (exit 1); --resume: byte-identical to the twin"
  ;;
*) fail "unknown case $case_name" ;;
esac
