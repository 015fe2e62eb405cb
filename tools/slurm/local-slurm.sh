#!/usr/bin/env bash
# A one-node Slurm on this machine for the sweep tests (docs/sweeps.md#slurm): Debian's slurm-wlm
# (slurmctld + slurmd) and munge, configured for localhost and started without systemd.
#   tools/slurm/local-slurm.sh start    install (as root, from Debian packages), configure, start, wait until up
#   tools/slurm/local-slurm.sh stop     stop the daemons
#   tools/slurm/local-slurm.sh status   exit 0 when sinfo answers
# Needs root (or sudo): the daemons, munge's key and /etc/slurm. A real cluster needs none of this:
# there only the sbatch options of a sweep change (docs/sweeps.md).
set -euo pipefail

state=/var/lib/millsim-slurm
conf=/etc/slurm/slurm.conf
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi

install() {
  local missing=()
  for p in slurm-wlm munge; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return
  echo "local-slurm: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  # policy-rc.d: the packages' postinst scripts must not try to start services (no systemd here)
  printf '#!/bin/sh\nexit 101\n' | $sudo tee /usr/sbin/policy-rc.d >/dev/null
  $sudo chmod +x /usr/sbin/policy-rc.d
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
  $sudo rm -f /usr/sbin/policy-rc.d
}

configure() {
  local cpus memory host
  cpus=$(nproc)
  memory=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 * 9 / 10 ))
  host=$(hostname -s)
  $sudo mkdir -p /etc/slurm "$state"/{ctld,d} /var/log/slurm /run/munge /var/lib/munge /var/log/munge /etc/munge
  # a slurm.conf that is not ours (a real installation) is kept aside, not overwritten
  if [ -f "$conf" ] && ! grep -q '^ClusterName=millsim-local' "$conf"; then
    $sudo mv "$conf" "$conf.before-millsim"
    echo "local-slurm: moved the existing $conf to $conf.before-millsim"
  fi
  # ClusterName, one node of this machine's CPUs, no cgroups (containers), root as SlurmUser so no
  # extra account is needed; the spool and logs live under $state.
  $sudo tee "$conf" >/dev/null <<EOF
ClusterName=millsim-local
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$state/ctld
SlurmdSpoolDir=$state/d
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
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
KillWait=10
MinJobAge=300
NodeName=$host CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
EOF
  # no cgroup.conf: slurmd autodetects; "CgroupPlugin=disabled" is not a plugin in Slurm 22.05
  $sudo rm -f /etc/slurm/cgroup.conf
  if [ ! -s /etc/munge/munge.key ]; then
    $sudo dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
  fi
  $sudo chown -R munge:munge /etc/munge /var/lib/munge /var/log/munge /run/munge 2>/dev/null || true
  $sudo chmod 0700 /etc/munge /var/lib/munge /var/log/munge
  $sudo chmod 0400 /etc/munge/munge.key
  $sudo chmod 0755 /run/munge
}

up() { timeout 5 sinfo -h -o '%T' 2>/dev/null | grep -qE '^(idle|mixed|allocated)'; }

start() {
  install
  if up; then echo "local-slurm: already up"; return; fi
  configure
  pgrep -x munged >/dev/null || $sudo runuser -u munge -- /usr/sbin/munged 2>/dev/null || $sudo /usr/sbin/munged --force
  pgrep -x slurmctld >/dev/null || $sudo /usr/sbin/slurmctld
  pgrep -x slurmd >/dev/null || $sudo /usr/sbin/slurmd || true  # a failure shows below, with the logs
  for _ in $(seq 60); do
    if up; then
      echo "local-slurm: up ($(sinfo -h -o '%P %D node(s), %c CPUs, %T'))"
      return
    fi
    $sudo scontrol update nodename="$(hostname -s)" state=resume >/dev/null 2>&1 || true
    sleep 1
  done
  echo "local-slurm: Slurm did not come up; the logs:" >&2
  tail -n 20 /var/log/slurm/slurmctld.log /var/log/slurm/slurmd.log >&2 || true
  exit 1
}

stop() {  # the daemons this script started: by the pid files its slurm.conf names, munged by its own
  for pid_file in "$state/slurmd.pid" "$state/slurmctld.pid" /run/munge/munged.pid; do
    if [ -s "$pid_file" ]; then $sudo kill "$(cat "$pid_file")" 2>/dev/null || true; fi
  done
}

case "${1:-start}" in
  start) start ;;
  stop) stop ;;
  status) up ;;
  *) echo "usage: $0 start|stop|status" >&2; exit 2 ;;
esac
