# Resume (issue 15): `tdswitch run` killed with -9 at a random moment, then `--resume OUT`, writes
# episodes.csv and policy files byte-identical to an uninterrupted twin (pretraining, and a
# deployment with the learned switch); a resume with another config, of a folder without
# checkpoints, or of a complete run is refused or does nothing, with a clear message. The kill
# moments are drawn from RESUME_SEED (printed; RESUME_SEED=N ctest -R cli.resume replays one).
source "$(dirname "$0")/common.sh"
seed=${RESUME_SEED:-$(( $(date +%s%N) % 1000 ))}
echo "RESUME_SEED=$seed"
RANDOM=$seed

# kill_and_resume NAME DELAY_MS ARGS...: a twin, then the same run killed with -9 after DELAY_MS
# and resumed (again, until it completes: a kill may come before the first episode's checkpoint).
# The kill must interrupt the run (run.json not complete, episodes.csv shorter than the twin's): a
# finished run resumes as "nothing to do" and would compare equal. When the run ended first, it is
# tried again with half the delay (not under 5 ms), up to 6 times; when it was killed before it
# wrote run.json, with twice the delay. The test fails if no kill interrupts it.
kill_and_resume() {
  local name=$1 delay=$2; shift 2
  run_t 120 "$TDSWITCH" run "$@" --out "$WORK/$name-twin" --quiet
  local full rows_at_kill="" attempt pid
  full=$(wc -l < "$WORK/$name-twin/episodes.csv")
  for attempt in 1 2 3 4 5 6; do
    rm -rf "$WORK/$name"
    "$TDSWITCH" run "$@" --out "$WORK/$name" --quiet --checkpoint-seconds 0.05 &  # not under timeout: its pid is tdswitch's
    pid=$!
    sleep "$(awk -v ms="$delay" 'BEGIN { printf "%.3f", ms / 1000 }')"
    kill -9 "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
    if [ ! -f "$WORK/$name/run.json" ]; then
      echo "attempt $attempt: killed after $delay ms, before the run wrote run.json; again with twice the delay"
      delay=$(( delay * 2 ))
      continue
    fi
    rows_at_kill=$(wc -l < "$WORK/$name/episodes.csv" 2>/dev/null || echo 0)
    if ! grep -q '"status": "complete"' "$WORK/$name/run.json" && [ "$rows_at_kill" -lt "$full" ]; then
      break
    fi
    echo "attempt $attempt: the kill after $delay ms did not interrupt the run ($rows_at_kill of $full rows); again with half the delay"
    rows_at_kill=""
    delay=$(( delay / 2 > 5 ? delay / 2 : 5 ))
  done
  [ -n "$rows_at_kill" ] || fail "$name: no kill -9 interrupted the run in 6 attempts"
  run_t 120 "$TDSWITCH" run "$@" --resume "$WORK/$name" --quiet 2> "$WORK/$name.err" || { cat "$WORK/$name.err" >&2; fail "$name: --resume failed"; }
  cmp "$WORK/$name-twin/episodes.csv" "$WORK/$name/episodes.csv" || fail "$name: episodes.csv differs from the twin's"
  for f in "$WORK/$name-twin"/policies/*.tdp; do
    cmp "$f" "$WORK/$name/policies/$(basename "$f")" || fail "$name: policies/$(basename "$f") differs from the twin's"
  done
  grep -q '"status": "complete"' "$WORK/$name/run.json" || fail "$name: run.json does not say complete"
  echo "ok: $name killed -9 after $delay ms ($rows_at_kill of $full rows, attempt $attempt), resumed: byte-identical to its twin ($(tail -n 1 "$WORK/$name.err"))"
}

kill_and_resume pretrain $(( 100 + RANDOM % 700 )) hallway-pretrain --episodes 3000 --seed 4
run_t 120 "$TDSWITCH" run hallway-pretrain --out "$WORK/pre" --episodes 300 --quiet
run_t 120 "$TDSWITCH" run hallway-switch-train --out "$WORK/st" --episodes 100 --llp "$WORK/pre/policies/llp.tdp" \
  --set switch_train.validate_every=0 --quiet
kill_and_resume deploy $(( 30 + RANDOM % 300 )) hallway-deploy --episodes 2000 --seed 5 \
  --llp "$WORK/pre/policies/llp.tdp" --hlp "$WORK/st/policies/hlp.tdp" --set env.schedule=random --set env.change_every=150

# Refusals: one line, exit 2, naming what is wrong; nothing in OUT changes.
expect() {  # expect CODE "what" "fragment" cmd...
  local code=$1 what=$2 fragment=$3; shift 3
  local rc=0
  run_t 60 "$@" > "$WORK/out" 2> "$WORK/err" || rc=$?
  [ "$rc" -eq "$code" ] || { cat "$WORK/err" >&2; fail "$what: exit $rc, expected $code"; }
  grep -qF -- "$fragment" "$WORK/err" || { cat "$WORK/err" >&2; fail "$what: stderr lacks '$fragment'"; }
  echo "ok: $what -> $(head -n 1 "$WORK/err")"
}
"$TDSWITCH" run hallway-pretrain --out "$WORK/x" --episodes 3000 --seed 4 --quiet &  # not under timeout: its pid is tdswitch's
xpid=$!
sleep 0.2
kill -9 $xpid 2>/dev/null || true
wait $xpid 2>/dev/null || true
before=$(sha256sum "$WORK/x/episodes.csv")
expect 2 "another seed" "the configuration differs from the run's" \
  "$TDSWITCH" run hallway-pretrain --resume "$WORK/x" --episodes 3000 --seed 5 --quiet
expect 2 "another experiment" "holds a run of 'hallway-pretrain'" \
  "$TDSWITCH" run hallway-deploy --resume "$WORK/x" --episodes 3000 --seed 4 --quiet
mv "$WORK/x/checkpoints" "$WORK/x-checkpoints"
expect 2 "no checkpoints" "no checkpoint in" "$TDSWITCH" run hallway-pretrain --resume "$WORK/x" --episodes 3000 --seed 4 --quiet
[ "$(sha256sum "$WORK/x/episodes.csv")" = "$before" ] || fail "a refused resume changed episodes.csv"
expect 2 "not a run's folder" "no run.json there" "$TDSWITCH" run hallway-pretrain --resume "$WORK/nothing" --quiet
expect 2 "--resume with --force" "--force would remove it" "$TDSWITCH" run hallway-pretrain --resume "$WORK/x" --force --quiet
expect 0 "a complete run" "complete already; nothing to do" \
  "$TDSWITCH" run hallway-pretrain --resume "$WORK/pretrain" --episodes 3000 --seed 4 --quiet
echo "OK: resume"
