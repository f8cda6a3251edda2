# shellcheck shell=bash
# A one-machine Slurm cluster in a scratch folder, for tests/slurm/slurm_test.sh (sourced, bash).
#
#   cluster_start DIR   writes DIR/slurm.conf, a MUNGE key, starts munged, slurmctld and slurmd
#                       (their sockets, ports, state and logs all in DIR) and waits until the node
#                       is idle; exports SLURM_CONF, so every client call (sbatch, squeue,
#                       scontrol) talks to this cluster
#   cluster_stop        stops the three daemons it started (by their process ids)
#
# Needs root (slurmd starts jobs as their user; SlurmUser=root) and Debian's slurm-wlm and munge.

cluster_pids=()

# A TCP port nobody listens on now (so parallel test runs and a system Slurm do not collide).
cluster_free_port() {
  python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

cluster_start() {
  local dir=$1 host ctld_port slurmd_port memory
  host=$(hostname -s)
  mkdir -p "$dir/munge" "$dir/state" "$dir/spool" "$dir/log"
  chmod 0711 "$dir/munge"  # clients reach the socket inside; the key stays the owner's (0400)
  # munged insists on a key readable by its user only.
  if [ ! -f "$dir/munge/munge.key" ]; then
    dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
    chmod 0400 "$dir/munge/munge.key"
  fi
  ctld_port=$(cluster_free_port)
  slurmd_port=$(cluster_free_port)
  while [ "$slurmd_port" = "$ctld_port" ]; do slurmd_port=$(cluster_free_port); done
  # Leave the machine some memory: the node offers half of what is free now, at most 4 GB.
  memory=$(awk '/^MemAvailable:/ { m = int($2 / 1024 / 2); if (m > 4096) m = 4096; print m }' /proc/meminfo)
  cat > "$dir/slurm.conf" <<CONF
ClusterName=sotbench-test
SlurmctldHost=$host
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
# cred_expire is also how long a requeued job waits before it may start again (default 120 s).
AuthInfo=socket=$dir/munge/munge.socket,cred_expire=10
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool/slurmd-%n
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
JobRequeue=1
# Finished jobs stay visible to scontrol for 10 minutes (there is no accounting database).
MinJobAge=600
# The node is taken as configured (2 CPUs), whatever the machine has.
SlurmdParameters=config_overrides
NodeName=$host CPUs=2 RealMemory=$memory State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF=$dir/slurm.conf
  munged --socket="$dir/munge/munge.socket" --key-file="$dir/munge/munge.key" --pid-file="$dir/munge/munged.pid" \
    --seed-file="$dir/munge/munge.seed" --log-file="$dir/log/munged.log" --force --foreground > "$dir/log/munged.stdout" 2>&1 &
  cluster_pids+=($!)
  local i
  for i in $(seq 1 50); do [ -S "$dir/munge/munge.socket" ] && break; sleep 0.1; done
  [ -S "$dir/munge/munge.socket" ] || { echo "cluster: munged did not start ($dir/log/munged.log)" >&2; return 1; }
  slurmctld -D -c -f "$SLURM_CONF" > "$dir/log/slurmctld.stdout" 2>&1 &
  cluster_pids+=($!)
  slurmd -D -f "$SLURM_CONF" -N "$host" > "$dir/log/slurmd.stdout" 2>&1 &
  cluster_pids+=($!)
  local state=""
  for i in $(seq 1 300); do
    state=$(sinfo -h -N -o '%T' 2>/dev/null | head -1 || true)
    [ "$state" = idle ] && return 0
    sleep 0.1
  done
  echo "cluster: the node is not idle after 30 s (state '${state}'); logs in $dir/log" >&2
  tail -n 20 "$dir/log/slurmctld.log" "$dir/log/slurmd.log" >&2 || true
  return 1
}

cluster_stop() {
  local pid i
  # Jobs first: a job step outlives a stopped slurmd, so every job of this cluster is cancelled
  # and waited for (at most 20 s) while the daemons still run.
  if [ -n "${SLURM_CONF:-}" ] && [ ${#cluster_pids[@]} -eq 3 ]; then
    scancel --quiet --full --user=root 2>/dev/null || true
    for i in $(seq 1 100); do
      [ -z "$(squeue -h -o %i 2>/dev/null)" ] && break
      sleep 0.2
    done
  fi
  # slurmd and slurmctld first (the newest), munged last; then wait for each.
  for ((i = ${#cluster_pids[@]} - 1; i >= 0; i--)); do kill "${cluster_pids[$i]}" 2>/dev/null || true; done
  for pid in "${cluster_pids[@]}"; do wait "$pid" 2>/dev/null || true; done
  cluster_pids=()
}
