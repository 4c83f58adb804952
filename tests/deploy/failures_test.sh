# Failures in real time and at the launcher (issue: failures named at once). $1 picks the case:
#   controller | switch   killed with SIGKILL mid-episode in real time: the plant names it within 2.5 s
#   plant                 killed with SIGKILL mid-episode in real time: the launcher names it within
#                         2.5 s, and no other node outlives the launch
#   sigterm-ROLE          SIGTERM to the plant, a controller or the switch mid-episode in real time:
#                         it ends within 1 s (the measured time is printed; the goal is 100 ms) and
#                         the run leaves summary.failed.json
#   stall                 every node stopped (SIGSTOP) for 1.5 s at once, as in a stall of the host,
#                         and a controller stopped for 0.5 s are ridden through, with the misses
#                         counted; stopped for 4 s, longer than the lease, the plant names it and the
#                         controller names its own stall, not a lost plant
#   launcher              the same --run twice is refused; the launcher killed with -9 takes every
#                         child with it within 1 s
# The moments are drawn from FAILURE_SEED (printed), so a failing draw can be replayed.
source "$(dirname "$0")/common.sh"
case_name=${1:?usage: failures_test.sh controller|switch|plant|sigterm-plant|sigterm-controller|sigterm-switch|stall|launcher}
seed=${FAILURE_SEED:-$(( $(date +%s%N) % 1000 ))}
echo "FAILURE_SEED=$seed"
make_policies hallway
now_ms() { echo $(( $(date +%s%N) / 1000000 )); }

# Starts a real-time launch into $T/$1 (run id $RUN_PREFIX-$1) and waits for its first episode.
start_realtime() {
  local name=$1
  timeout 120 "$TDSWITCH_BIN/tdswitch-launch" hallway-deploy --out "$T/$name" --run "$RUN_PREFIX-$name" \
    --pace realtime --episodes 50 --seed 3 --llp "$LLP" --hlp "$HLP" --quiet > "$T/$name.out" 2>&1 &
  LAUNCH=$!
  STARTED+=($LAUNCH)
  for _ in $(seq 400); do
    [ -f "$T/$name/episodes.csv" ] && [ "$(rows "$T/$name/episodes.csv")" -gt 2 ] && break
    sleep 0.05
  done
  [ -f "$T/$name/episodes.csv" ] || { cat "$T/$name.out" >&2; fail "no first episode within 20 s"; }
  sleep "0.$(( 2 + seed % 7 ))"  # mid-episode: an episode lasts seconds in real time
}
pid_of() { awk -v r="$2" '$1 == r { print $2 }' "$T/$1/logs/pids.txt"; }
# Milliseconds from $2 (ms) until file $3 contains $4, or fail after $5 ms.
time_until_line() {
  local what=$1 since=$2 file=$3 text=$4 limit=$5
  while [ $(( $(now_ms) - since )) -lt "$limit" ]; do
    if grep -q -- "$text" "$file" 2> /dev/null; then echo $(( $(now_ms) - since )); return 0; fi
    sleep 0.02
  done
  echo "--- $file:" >&2
  cat "$file" >&2 || true
  fail "$what: '$text' not in $(basename "$file") within $limit ms"
}
# Sets rc to the exit status of background job $1 (not in a $(...): a subshell cannot wait for it).
wait_rc() {
  set +e
  wait "$1"
  rc=$?
  set -e
}

case $case_name in
controller | switch)
  role=$([ "$case_name" = controller ] && echo controller/diana || echo switch/team)
  start_realtime "$case_name"
  kill -9 "$(pid_of "$case_name" "$role")"
  killed=$(now_ms)
  ms=$(time_until_line "plant" "$killed" "$T/$case_name/logs/plant.log" "lost participant $role" 2500)
  wait_rc "$LAUNCH"
  [ "$rc" -eq 1 ] || fail "tdswitch-launch exited $rc (a lost peer is a runtime failure: 1)"
  grep -q "$role" "$T/$case_name.out" || fail "the launcher did not name $role"
  [ -f "$T/$case_name/summary.failed.json" ] || fail "no summary.failed.json"
  echo "OK: real time, $role killed mid-episode, named by the plant after $ms ms"
  ;;
plant)
  start_realtime plant
  kill -9 "$(pid_of plant plant)"
  killed=$(now_ms)
  ms=$(time_until_line "launcher" "$killed" "$T/plant.out" "error: plant" 2500)
  wait_rc "$LAUNCH"
  [ "$rc" -eq 1 ] || fail "tdswitch-launch exited $rc after its plant was killed (expected 1)"
  for role in controller/diana controller/sharon switch/team; do
    pid=$(pid_of plant "$role")
    ! kill -0 "$pid" 2> /dev/null || fail "$role (pid $pid) outlived the launch"
  done
  echo "OK: real time, the plant killed mid-episode, named by the launcher after $ms ms: $(grep -m1 'error: plant' "$T/plant.out")"
  ;;
sigterm-plant | sigterm-controller | sigterm-switch)
  role=${case_name#sigterm-}
  role=$([ "$role" = plant ] && echo plant || { [ "$role" = controller ] && echo controller/diana || echo switch/team; })
  start_realtime "$case_name"
  victim=$(pid_of "$case_name" "$role")
  kill -0 "$victim" 2> /dev/null || { cat "$T/$case_name.out" "$T/$case_name"/logs/*.log >&2; fail "$role is not running"; }
  kill -TERM "$victim"
  sent=$(now_ms)
  # Until it has exited (a zombie counts as gone: the launcher reaps it every 10 ms).
  while [ -d "/proc/$victim" ] && [ "$(awk '{ print $3 }' "/proc/$victim/stat" 2> /dev/null)" != Z ] &&
    [ $(( $(now_ms) - sent )) -lt 3000 ]; do sleep 0.002; done
  ms=$(( $(now_ms) - sent ))
  [ "$ms" -lt 1000 ] || fail "$role took $ms ms to end after SIGTERM"
  wait_rc "$LAUNCH"
  [ "$rc" -ne 0 ] || fail "the launcher exited 0 after $role was terminated"
  log="$T/$case_name/logs/$(echo "$role" | tr / -).log"
  grep -q "signal\|interrupted" "$log" || { cat "$log" >&2; fail "$role does not say it was stopped by a signal"; }
  [ -f "$T/$case_name/summary.failed.json" ] || fail "no summary.failed.json"
  grep -q '"error"' "$T/$case_name/summary.failed.json" || fail "summary.failed.json names no error"
  echo "OK: real time, $role ended ${ms} ms after SIGTERM (polled every 2 ms); summary.failed.json: $(python3 -c \
    "import json,sys; print(json.load(open(sys.argv[1]))['error'])" "$T/$case_name/summary.failed.json")"
  ;;
stall)
  start_realtime stall
  nodes=$(awk '$1 != "launcher" { print $2 }' "$T/stall/logs/pids.txt")
  kill -STOP $nodes
  sleep 1.5
  kill -CONT $nodes
  sleep 1
  kill -0 "$(pid_of stall plant)" 2> /dev/null || { cat "$T/stall/logs/plant.log" >&2; fail "a 1.5 s stall of every node ended the run"; }
  victim=$(pid_of stall controller/diana)
  kill -STOP "$victim"
  sleep 0.5
  kill -CONT "$victim"
  sleep 1
  kill -0 "$(pid_of stall plant)" 2> /dev/null || { cat "$T/stall/logs/plant.log" >&2; fail "a 0.5 s stall ended the run"; }
  kill -STOP "$victim"
  stopped=$(now_ms)
  ms=$(time_until_line "plant" "$stopped" "$T/stall/logs/plant.log" "lost participant controller/diana" 4000)
  sleep 3.5
  kill -CONT "$victim"
  wait_rc "$LAUNCH"
  [ "$rc" -eq 1 ] || fail "tdswitch-launch exited $rc"
  grep -q "stalled" "$T/stall/logs/controller-diana.log" ||
    { cat "$T/stall/logs/controller-diana.log" >&2; fail "the stalled controller did not name its own stall"; }
  ! grep -q "lost participant plant" "$T/stall/logs/controller-diana.log" ||
    fail "the stalled controller claims that the plant was lost"
  misses=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['realtime']['deadline_misses'])" \
    "$T/stall/summary.failed.json")
  [ "$misses" -gt 0 ] || fail "the stalls left no deadline misses in summary.failed.json"
  echo "OK: a 1.5 s stall of every node and a 0.5 s one of a controller ridden through; a 4 s one named by the plant after $ms ms; $misses deadline misses counted;" \
    "the controller says: $(grep stalled "$T/stall/logs/controller-diana.log" | tail -1)"
  ;;
launcher)
  start_realtime first
  set +e
  timeout 60 "$TDSWITCH_BIN/tdswitch-launch" hallway-deploy --out "$T/second" --run "$RUN_PREFIX-first" \
    --pace realtime --episodes 5 --llp "$LLP" --hlp "$HLP" --quiet > "$T/second.out" 2>&1
  rc=$?
  set -e
  [ "$rc" -eq 2 ] || { cat "$T/second.out" >&2; fail "a second launch with a live run id exited $rc, not 2"; }
  grep -q "is live" "$T/second.out" || fail "the refusal does not say the run id is live"
  [ ! -f "$T/second/logs/pids.txt" ] || fail "the refused launch started nodes"
  children=$(awk '$1 != "launcher" { print $2 }' "$T/first/logs/pids.txt")
  kill -9 "$(pid_of first launcher)"  # not $LAUNCH: that is the timeout(1) around it
  killed=$(now_ms)
  left=1
  while [ $(( $(now_ms) - killed )) -lt 3000 ]; do
    left=0
    for p in $children; do kill -0 "$p" 2> /dev/null && [ "$(cut -d' ' -f3 "/proc/$p/stat")" != Z ] && left=1; done
    [ "$left" -eq 0 ] && break
    sleep 0.02
  done
  ms=$(( $(now_ms) - killed ))
  [ "$left" -eq 0 ] || fail "children still run 3 s after the launcher was killed"
  [ "$ms" -le 1000 ] || fail "the children took $ms ms to end after the launcher was killed (limit 1 s)"
  echo "OK: a live run id refused: $(head -1 "$T/second.out"); launcher killed with -9, children gone after $ms ms"
  ;;
*) fail "unknown case $case_name" ;;
esac
