# Sourced: start_slurm_cluster DIR starts a one-node Slurm cluster in DIR on 127.0.0.1 (munged with
# its own key and socket, as user munge; slurmctld and slurmd with their own slurm.conf, ports, state
# and spool), exports SLURM_CONF, and stops each daemon by its pid on EXIT (stop_cluster). Needs
# root. Every wait has a timeout. Used by cli.slurm_sweep and bench/sweep_bench.sh.
start_slurm_cluster() {
C=$1
export PATH=$PATH:/usr/sbin
mkdir -p "$C/munge" "$C/munge-key" "$C/state" "$C/spool" "$C/log"
chown munge:munge "$C/munge" "$C/munge-key"; chmod 755 "$C/munge"; chmod 700 "$C/munge-key"
pids=()
stop_cluster() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done; kill -9 "$p" 2>/dev/null || true; done
  pids=()
}
trap 'stop_cluster; rm -rf "$WORK"' EXIT
chmod 755 "$(dirname "$C")"

# munged: its own key, socket, pid, log and seed files, as user munge.
mungekey -c -k "$C/munge-key/munge.key" >/dev/null 2>&1
chown munge:munge "$C/munge-key/munge.key"; chmod 600 "$C/munge-key/munge.key"
SOCK=$C/munge/munge.socket
run_t 10 runuser -u munge -- munged --socket="$SOCK" --key-file="$C/munge-key/munge.key" --pid-file="$C/munge/munged.pid" \
  --log-file="$C/munge/munged.log" --seed-file="$C/munge/munged.seed"
for _ in $(seq 100); do [ -s "$C/munge/munged.pid" ] && break; sleep 0.1; done
[ -s "$C/munge/munged.pid" ] || fail "munged did not start: $(cat "$C/munge/munged.log" 2>/dev/null)"
pids+=("$(cat "$C/munge/munged.pid")")

HOST=$(hostname -s)
PORT=$(( 20000 + ($$ % 20000) ))
export SLURM_CONF=$C/slurm.conf
cat > "$SLURM_CONF" <<CONF
ClusterName=tdswitchtest
SlurmctldHost=$HOST(127.0.0.1)
SlurmUser=root
SlurmctldPort=$PORT
SlurmdPort=$((PORT + 1))
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$SOCK
StateSaveLocation=$C/state
SlurmdSpoolDir=$C/spool
SlurmctldPidFile=$C/slurmctld.pid
SlurmdPidFile=$C/slurmd.pid
SlurmctldLogFile=$C/log/slurmctld.log
SlurmdLogFile=$C/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
KillWait=10
MinJobAge=600
MessageTimeout=5
NodeName=$HOST NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=4000
PartitionName=test Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -D -f "$SLURM_CONF" >"$C/log/slurmctld.out" 2>&1 & pids+=($!)
slurmd -D -f "$SLURM_CONF" >"$C/log/slurmd.out" 2>&1 & pids+=($!)
for _ in $(seq 60); do [ "$(sinfo -h -o %t 2>/dev/null)" = idle ] && break; sleep 0.5; done
[ "$(sinfo -h -o %t 2>/dev/null)" = idle ] || fail "the node is not idle: $(sinfo 2>&1); $(tail -5 "$C/log/slurmctld.log")"
}
