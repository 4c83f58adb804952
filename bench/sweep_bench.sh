#!/usr/bin/env bash
# The sweep runners' cost (docs/cluster.md, "Speed"): `reproduce --plan` of the full reproduction;
# the same small cross-LLP plan on the local pool (--jobs 2) and on a one-node Slurm cluster (2 CPUs,
# tests/cli/slurm_cluster.sh), as a ratio of wall times; the time from `sweep submit` to the first
# job running; and each stage's CPU seconds from the jobs' timing records. Needs root (slurmd).
# Usage: TDSWITCH=build/bin/tdswitch bash bench/sweep_bench.sh
set -euo pipefail
TDSWITCH=$(realpath "${TDSWITCH:?set TDSWITCH to the tdswitch binary}")
WORK=$(mktemp -d /tmp/tdswitch-bench.XXXXXX)
fail() { echo "FAIL: $*" >&2; exit 1; }
run_t() { local t=$1; shift; timeout --kill-after=5 "$t" "$@"; }
now() { date +%s.%N; }
[ "$(id -u)" = 0 ] || { echo "sweep_bench: needs root (slurmd)"; exit 77; }
source "$(dirname "$0")/../tests/cli/slurm_cluster.sh"

for i in 1 2 3; do
  t0=$(now); run_t 60 "$TDSWITCH" reproduce --plan "$WORK/full$i" >/dev/null; t1=$(now)
  echo "reproduce --plan (full, 5 seeds): $(echo "$t1 - $t0" | bc) s"
done

ARGS=(--pretrain-seeds 1,2 --switch-seeds 1 --seeds 1,2 --schedules hard,random500 --modes learned,off,success-threshold
      --set pretrain.episodes=600 --set pretrain.eval_episodes=0 --set switch_train.episodes=1000
      --set switch_train.candidates=1 --set switch_train.validate_every=500 --set switch_train.validation_episodes=100
      --set switch_train.screen_episodes=5 --set switch.calibration_episodes=20 --quiet)
run_t 60 "$TDSWITCH" evaluate --plan "$WORK/local" "${ARGS[@]}" >/dev/null
run_t 60 "$TDSWITCH" evaluate --plan "$WORK/slurm" "${ARGS[@]}" >/dev/null
t0=$(now); run_t 900 "$TDSWITCH" sweep run "$WORK/local" --jobs 2 --quiet; t1=$(now)
local_wall=$(echo "$t1 - $t0" | bc)

start_slurm_cluster "$WORK/cluster"
t0=$(now); run_t 60 "$TDSWITCH" sweep submit "$WORK/slurm" --slurm >/dev/null
first=
for _ in $(seq 6000); do
  if ls "$WORK/slurm/plan/state/pretraining/"*.json >/dev/null 2>&1; then first=$(now); break; fi
  sleep 0.01
done
for _ in $(seq 1800); do [ -z "$(squeue -h --me)" ] && break; sleep 0.5; done
t1=$(now)
slurm_wall=$(echo "$t1 - $t0" | bc)
run_t 60 "$TDSWITCH" sweep status "$WORK/slurm" | head -1
echo "local pool (--jobs 2): $local_wall s; Slurm (2 CPUs): $slurm_wall s; ratio $(echo "scale=2; $slurm_wall / $local_wall" | bc)"
echo "submit to the first job running: $(echo "$first - $t0" | bc) s"
/usr/bin/python3 - "$WORK/local" "$WORK/slurm" <<'PY'
import glob, json, sys
for d in sys.argv[1:]:
    for st in ("pretraining", "switch-training", "deployment"):
        r = [json.load(open(f)) for f in glob.glob(f"{d}/plan/state/{st}/*.json")]
        print(f"{d.rsplit('/', 1)[1]:>6} {st:>16}: {len(r)} jobs, {sum(x['cpu_seconds'] for x in r):.1f} CPU s, "
              f"{sum(x['seconds'] for x in r):.1f} job s")
PY
