#!/usr/bin/env bash
# A cross-LLP evaluate plan on a real one-node Slurm cluster (Debian's slurm-wlm and munge), started
# in a temporary folder on 127.0.0.1 with its own munge key and socket, ports, state and spool:
# submitted, one job of the last stage cancelled mid-run (status names it, collect refuses, a second
# submit runs only that job and resumes it from its checkpoint), collected, and compared with the
# same plan run by the local pool: every episodes.csv and policy file and the tables identical. Each
# job's timing record holds its Slurm job and array task ids. Then slurmctld is stopped and submit
# fails within its timeout naming sbatch's message. Needs root (slurmd): skipped (77) otherwise.
source "$(dirname "$0")/common.sh"
[ "$(id -u)" = 0 ] || { echo "SKIP: slurmd needs root"; exit 77; }
for b in munged mungekey slurmctld slurmd sbatch squeue scancel sinfo; do
  command -v "$b" >/dev/null || [ -x "/usr/sbin/$b" ] || { echo "SKIP: $b is not installed (slurm-wlm, munge)"; exit 77; }
done
source "$(dirname "$0")/slurm_cluster.sh"
start_slurm_cluster "$WORK/cluster"
echo "cluster: up (slurmctld port $PORT, munge socket $SOCK)"

ARGS=(--pretrain-seeds 1,2 --switch-seeds 1 --seeds 1,2 --schedules hard,random500 --modes learned,off,success-threshold
      --set pretrain.episodes=600 --set pretrain.eval_episodes=0 --set switch_train.episodes=1000
      --set switch_train.candidates=1 --set switch_train.validate_every=500 --set switch_train.validation_episodes=100
      --set switch_train.screen_episodes=5 --set switch.calibration_episodes=20 --quiet)
S=$WORK/slurm; L=$WORK/local
run_t 60 "$TDSWITCH" evaluate --plan "$S" "${ARGS[@]}"
run_t 600 "$TDSWITCH" evaluate --out "$L" "${ARGS[@]}"

# Waits until the plan's Slurm jobs have left the queue.
wait_queue_empty() {
  for _ in $(seq 600); do [ -z "$(squeue -h --me 2>/dev/null)" ] && return 0; sleep 0.5; done
  fail "Slurm jobs still queued after 300 s: $(squeue --me)"
}
record() { python3 -c "import json,sys; r=json.load(open(sys.argv[1])); print(r.get(sys.argv[2],''))" "$1" "$2" 2>/dev/null || true; }

run_t 60 "$TDSWITCH" sweep submit "$S" --slurm --max-running 2 --sbatch-arg=--open-mode=append | tee "$WORK/submit1"
grep -q "^pretraining: 2 jobs as Slurm array" "$WORK/submit1" || fail "first submit: $(cat "$WORK/submit1")"
grep -q "^deployment: 32 jobs as Slurm array .* (after " "$WORK/submit1" || fail "no chained deployment array"

# Cancel a random500 deployment (5,000 episodes) while it runs. One that ends before the cancel lands
# is done (checked below); then the next one is tried.
victim=; tried=" "
candidates=(8 9 10 11 12 13 14 15 24 25 26 27 28 29 30 31)
for _ in $(seq 6000); do
  running=$(cd "$S/plan/state/deployment" 2>/dev/null && grep -l '"status": "running"' \
            $(printf '%s.json ' "${candidates[@]}") 2>/dev/null || true)
  for f in $running; do
    i=${f%.json}
    case "$tried" in *" $i "*) continue ;; esac
    tried="$tried$i "
    f=$S/plan/state/deployment/$f
    task="$(record "$f" slurm_array_job_id)_$i"
    scancel "$task"
    for _ in $(seq 300); do [ "$(record "$f" status)" != running ] && break; sleep 0.1; done
    if [ "$(record "$f" status)" = stopped ]; then victim=$i; break 2; fi
    echo "deployment/$i ended before the cancel of $task landed ($(record "$f" status)); trying another"
  done
  [ "$(ls "$S/plan/state/deployment" 2>/dev/null | wc -l)" -lt 32 ] || [ -n "$(squeue -h --me)" ] || break
  sleep 0.02
done
[ -n "$victim" ] || fail "no random500 deployment could be cancelled while it ran (tried:$tried)"
echo "cancelled: deployment/$victim (Slurm task $task) mid-run"
wait_queue_empty
status=$(run_t 60 "$TDSWITCH" sweep status "$S")
echo "$status"
grep -q "35 done, 0 running, 1 failed, 0 missing" <<<"$status" || fail "status after the cancel: $status"
grep -q "^failed: deployment/$victim " <<<"$status" || fail "status does not name deployment/$victim"
# The same job as if killed -9 on another node: its record says running on node-b, and Slurm no longer
# lists its task. Status judges it ended (not running), but not a job that started after it asked Slurm.
rec=$S/plan/state/deployment/$victim.json; cp "$rec" "$WORK/victim.json"
fake_running() {
  /usr/bin/python3 -c 'import json, sys, time; r = json.load(open(sys.argv[1])); r.update(status="running", host="node-b", pid=1, started=time.time() + float(sys.argv[2])); json.dump(r, open(sys.argv[1], "w"))' "$rec" "$1"
}
fake_running -60
status=$(run_t 60 "$TDSWITCH" sweep status "$S")
grep -q "35 done, 0 running, 1 failed, 0 missing" <<<"$status" && grep -q "^failed: deployment/$victim .*ended while running" <<<"$status" \
  || fail "a job killed on another node (its Slurm task gone) is not judged ended: $status"
fake_running 3600
status=$(run_t 60 "$TDSWITCH" sweep status "$S")
grep -q "35 done, 1 running, 0 failed, 0 missing" <<<"$status" || fail "a job started after squeue answered was judged: $status"
cp "$WORK/victim.json" "$rec"
echo "killed on another node: judged ended from squeue; one started after squeue answered: still running"
set +e; out=$(run_t 60 "$TDSWITCH" sweep collect "$S" --quiet 2>&1); rc=$?; set -e
[ $rc -ne 0 ] && grep -q "deployment/$victim" <<<"$out" || fail "collect did not refuse naming the job: $out"
echo "collect refused: $(echo "$out" | head -1)"

run_t 60 "$TDSWITCH" sweep submit "$S" --slurm --sbatch-arg=--open-mode=append | tee "$WORK/submit2"
[ "$(wc -l < "$WORK/submit2")" = 1 ] && grep -q "^deployment: 1 jobs as Slurm array" "$WORK/submit2" \
  || fail "the second submit did not submit only the cancelled job: $(cat "$WORK/submit2")"
wait_queue_empty
grep -q "resuming hallway-deploy after episode" "$S/plan/logs/deployment/$victim.log" \
  || fail "the resubmitted job did not resume from its checkpoint: $(cat "$S/plan/logs/deployment/$victim.log")"
echo "resubmitted: deployment/$victim resumed from its checkpoint"
run_t 120 "$TDSWITCH" sweep collect "$S" --quiet
echo "collected"

# The cluster ran every job: each record holds its Slurm ids, the task id being the job's index.
for st in pretraining switch-training deployment; do
  for f in "$S/plan/state/$st"/*.json; do
    i=$(basename "$f" .json)
    [ -n "$(record "$f" slurm_job_id)" ] || fail "$f: no SLURM_JOB_ID"
    [ "$(record "$f" slurm_array_task_id)" = "$i" ] || fail "$f: SLURM_ARRAY_TASK_ID is not $i"
  done
done
echo "records: every job has its SLURM_JOB_ID and SLURM_ARRAY_TASK_ID"

# The same bytes as the local pool's: runs and tables (apart from the timing line and keys).
n=0
while IFS= read -r f; do
  cmp -s "$S/$f" "$L/$f" || fail "$f differs between Slurm and the local pool"; n=$((n + 1))
done < <(cd "$L" && find . \( -name episodes.csv -o -name '*.tdp' \) -not -path '*/checkpoints/*' | sort)
[ "$n" = 82 ] || fail "compared $n run files, expected 82 (episodes.csv and policies of 36 runs)"
diff <(grep -v '^Wall time' "$S/cross_evaluation.md") <(grep -v '^Wall time' "$L/cross_evaluation.md") \
  || fail "cross_evaluation.md differs"
/usr/bin/python3 - "$S/cross_evaluation.json" "$L/cross_evaluation.json" <<'PY' || fail "cross_evaluation.json differs"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
for t in (a, b):
    for k in ("wall_time_s", "job_seconds", "cpu_seconds", "hosts"):
        t.pop(k, None)
sys.exit(0 if a == b else 1)
PY
echo "identical: $n run files, cross_evaluation.md and .json (apart from timing)"

# slurmctld unreachable: submit fails within its timeout, naming sbatch's own message (a fresh plan:
# no earlier submission to ask squeue about).
run_t 60 "$TDSWITCH" evaluate --plan "$WORK/fresh" "${ARGS[@]}" >/dev/null
kill "${pids[1]}"; wait "${pids[1]}" 2>/dev/null || true
start=$(date +%s)
set +e; out=$(run_t 90 "$TDSWITCH" sweep submit "$WORK/fresh" --slurm --timeout 20 2>&1); rc=$?; set -e
took=$(( $(date +%s) - start ))
[ $rc -ne 0 ] && [ $took -le 40 ] || fail "submit without slurmctld: exit $rc after $took s: $out"
grep -q "sbatch" <<<"$out" || fail "the message does not name sbatch: $out"
[ ! -e "$WORK/fresh/plan/slurm.json" ] || fail "a failed submit recorded a submission"
echo "slurmctld down: submit failed after $took s: $out"
echo "slurm sweep: ok"
