#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for `sinew sweep --slurm` (docs/studies.md).
#
# Installs Debian's slurm-wlm and munge (needs root and apt), writes a
# slurm.conf whose only node is this machine (its line from `slurmd -C`),
# starts munged, slurmctld and slurmd, and waits until `sinfo` shows the node
# idle. Idempotent: run it again and it reuses what is installed and running.
# No cgroups (proctrack/linuxproc), so it also works inside a container.
set -euo pipefail

log() { echo "slurm_cluster: $*"; }
need_root() { [ "$(id -u)" = 0 ] || { echo "slurm_cluster: must run as root (apt-get, daemons)" >&2; exit 1; }; }
need_root

if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null || ! command -v munged >/dev/null; then
  log "installing slurm-wlm and munge"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends slurm-wlm munge >/dev/null
fi

conf_dir=/etc/slurm
[ -d /etc/slurm-llnl ] && [ ! -d /etc/slurm ] && conf_dir=/etc/slurm-llnl
mkdir -p "$conf_dir" /var/spool/slurmctld /var/spool/slurmd /var/log/slurm /run/munge /var/lib/munge /var/log/munge

# munge: a key, and the daemon.
if [ ! -s /etc/munge/munge.key ]; then
  log "creating the munge key"
  mkdir -p /etc/munge
  dd if=/dev/urandom bs=1 count=1024 of=/etc/munge/munge.key status=none
fi
chown -R munge:munge /etc/munge /run/munge /var/lib/munge /var/log/munge 2>/dev/null || true
chmod 0700 /etc/munge
chmod 0400 /etc/munge/munge.key
if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
  log "starting munged"
  if id munge >/dev/null 2>&1; then
    runuser -u munge -- /usr/sbin/munged --force
  else
    /usr/sbin/munged --force
  fi
  for _ in $(seq 50); do munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && break; sleep 0.1; done
fi

# slurm.conf: this host, its CPUs and memory as slurmd sees them.
host=$(hostname -s)
node_line=$(slurmd -C | head -n 1)
conf="$conf_dir/slurm.conf"
new_conf=$(cat <<EOF
# One-node cluster written by tools/slurm_cluster.sh.
ClusterName=sinew
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
SlurmctldPidFile=/run/slurmctld.pid
SlurmdPidFile=/run/slurmd.pid
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MaxArraySize=10001
SlurmdTimeout=300
InactiveLimit=0
MinJobAge=300
$node_line State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
)
if [ ! -f "$conf" ] || [ "$(cat "$conf")" != "$new_conf" ]; then
  log "writing $conf"
  printf '%s\n' "$new_conf" > "$conf"
  changed=1
else
  changed=0
fi
# Some Debian releases ship a cgroup.conf default; with proctrack/linuxproc it is unused.

running() { pgrep -x "$1" >/dev/null 2>&1; }
if [ "$changed" = 1 ]; then
  # A new configuration: restart what runs (only the Slurm daemons, by their pid files).
  for pidfile in /run/slurmd.pid /run/slurmctld.pid; do
    if [ -s "$pidfile" ]; then kill "$(cat "$pidfile")" 2>/dev/null || true; fi
  done
  sleep 1
fi
if ! running slurmctld; then log "starting slurmctld"; slurmctld; fi
if ! running slurmd; then log "starting slurmd"; slurmd; fi

log "waiting for the node to be idle"
for _ in $(seq 120); do
  state=$(sinfo -h -N -o '%T' 2>/dev/null | head -n 1 || true)
  case "$state" in
    idle|mixed|allocated) log "node $host is $state"; sinfo; exit 0 ;;
    down*|drain*) scontrol update NodeName="$host" State=RESUME 2>/dev/null || true ;;
  esac
  sleep 0.5
done
echo "slurm_cluster: the node did not become idle in 60 s; sinfo says: $(sinfo 2>&1)" >&2
tail -n 20 /var/log/slurm/slurmctld.log /var/log/slurm/slurmd.log >&2 || true
exit 1
