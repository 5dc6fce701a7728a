# A one-node Slurm cluster of this machine, for the tests and benchmarks that need one (sourced).
#
#   slurm_start DIR   start munged, slurmctld and slurmd with their state, logs, munge socket and
#                     configuration in DIR, on free loopback ports; SLURM_CONF is exported. 0 once
#                     the node is idle; 77 (skip) without the packages or without root; 1 on failure
#   slurm_stop        stop exactly the daemons slurm_start started, by their pids
#
# Root, munge authentication on a socket of its own (so it never meets another munged), cgroup v1,
# no accounting: the recipe measured to work with Debian 12's slurm-wlm 22.05.
SLURM_PIDS=()

slurm_start() {
  local W=$1 H p1 p2 s pid
  for exe in munged slurmctld slurmd sbatch sinfo; do
    command -v "$exe" > /dev/null || { echo "SKIP: $exe not installed (scripts/install-deps)"; return 77; }
  done
  [ "$(id -u)" -eq 0 ] || { echo "SKIP: a Slurm cluster of this machine runs as root"; return 77; }
  [ -r /etc/munge/munge.key ] || { echo "SKIP: no /etc/munge/munge.key (the munge package makes it)"; return 77; }
  mkdir -p "$W"/spool "$W"/state "$W"/log
  H=$(hostname)
  read -r p1 p2 < <(python3 -c 'import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
  cat > "$W/slurm.conf" <<CONF
ClusterName=hexsim-test
SlurmctldHost=$H
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$p1
SlurmdPort=$p2
AuthType=auth/munge
AuthInfo=socket=$W/munge.sock
StateSaveLocation=$W/state
SlurmdSpoolDir=$W/spool
SlurmctldPidFile=$W/ctld.pid
SlurmdPidFile=$W/d.pid
SlurmctldLogFile=$W/log/ctld.log
SlurmdLogFile=$W/log/d.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
NodeName=$H CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=$H Default=YES MaxTime=INFINITE State=UP
CONF
  printf 'CgroupPlugin=cgroup/v1\nIgnoreSystemd=yes\n' > "$W/cgroup.conf"
  export SLURM_CONF=$W/slurm.conf
  munged --force --socket="$W/munge.sock" --pid-file="$W/munged.pid" --log-file="$W/log/munged.log" \
    --seed-file="$W/munge.seed" || { echo "munged did not start" >&2; return 1; }
  SLURM_PIDS+=("$(cat "$W/munged.pid")")
  slurmctld -f "$SLURM_CONF" || { echo "slurmctld did not start" >&2; return 1; }
  for _ in $(seq 50); do [ -s "$W/ctld.pid" ] && break; sleep 0.1; done
  SLURM_PIDS+=("$(cat "$W/ctld.pid")")
  slurmd -f "$SLURM_CONF" || { echo "slurmd did not start" >&2; return 1; }
  for _ in $(seq 50); do [ -s "$W/d.pid" ] && break; sleep 0.1; done
  SLURM_PIDS+=("$(cat "$W/d.pid")")
  for _ in $(seq 100); do
    s=$(sinfo -h -o %T 2> /dev/null)
    [ "$s" = idle ] && return 0
    sleep 0.2
  done
  echo "the Slurm node never became idle (state '$s'); logs in $W/log" >&2
  return 1
}

slurm_stop() {
  local pid i
  # slurmd, slurmctld, then munged: the reverse of the start
  for ((i = ${#SLURM_PIDS[@]} - 1; i >= 0; i--)); do
    pid=${SLURM_PIDS[i]}
    [ -n "$pid" ] && kill "$pid" 2> /dev/null
    for _ in $(seq 50); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
  done
  SLURM_PIDS=()
}
