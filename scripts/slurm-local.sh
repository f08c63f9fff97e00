#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for trying `gdrag campaign --scheduler slurm` and
# for its tests: munged, slurmctld and slurmd run as plain background daemons (no systemd, no
# cgroups), with one node "localhost" holding this machine's CPUs and one partition "debug".
#
#   scripts/slurm-local.sh install             Debian's slurm-wlm and munge
#   scripts/slurm-local.sh start [--install]   start it (--install: install first)
#   scripts/slurm-local.sh stop                stop it and forget its jobs
#   scripts/slurm-local.sh status              exit 0 when it answers
#   scripts/slurm-local.sh start --for-tests   the Slurm tests' fixture: start it when Slurm is
#                                              installed and none answers, and mark it as theirs
#   scripts/slurm-local.sh stop --for-tests    stop it only when the fixture started it
#
# The state lives in $GDRAG_SLURM_DIR (default /tmp/gdrag-slurm): slurm.conf, logs, spool.
# Clients find the cluster through SLURM_CONF, or through /etc/slurm/slurm.conf, which start
# links to it when that file does not exist (and stop removes the link again).
set -euo pipefail
dir=${GDRAG_SLURM_DIR:-/tmp/gdrag-slurm}
conf=$dir/slurm.conf
system_conf=/etc/slurm/slurm.conf
sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi

usage() { echo "usage: $0 install | start [--install | --for-tests] | stop [--for-tests] | status" >&2; exit 2; }
marker=$dir/started-for-tests

install_packages() {
  local missing=()
  for p in slurm-wlm munge; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [[ ${#missing[@]} -gt 0 ]]; then
    "${sudo_cmd[@]}" apt-get update -qq
    DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
  fi
}

answers() { SLURM_CONF=$conf timeout 5 scontrol ping 2>/dev/null | grep -q "is UP"; }

write_config() {
  local cpus user
  cpus=$(nproc)
  user=$(id -un)
  mkdir -p "$dir/spool" "$dir/state" "$dir/log"
  cat > "$conf" <<CONF
# Written by gdrag's scripts/slurm-local.sh: a one-node cluster for tests.
ClusterName=gdrag-local
SlurmctldHost=localhost
SlurmUser=$user
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldPort=6817
SlurmdPort=6818
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
# Quick turnarounds for tests: the time limit is enforced within seconds of its end, a job
# gets 10 s between SIGTERM and SIGKILL, and finished jobs stay listed for 10 minutes.
KillWait=10
OverTimeLimit=0
MinJobAge=600
SchedulerParameters=sched_interval=2
NodeName=localhost CPUs=$cpus State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
}

start() {
  local for_tests=false
  [[ ${1:-} == --install ]] && install_packages
  [[ ${1:-} == --for-tests ]] && for_tests=true
  for tool in munged slurmctld slurmd scontrol; do
    if ! command -v "$tool" > /dev/null; then
      if $for_tests; then echo "slurm-local: $tool not installed: the Slurm tests skip"; return; fi
      echo "$0: $tool not found: run '$0 start --install'" >&2
      exit 1
    fi
  done
  if answers; then echo "slurm-local: already running ($conf)"; return; fi
  write_config
  if [[ ! -e $system_conf ]]; then
    "${sudo_cmd[@]}" mkdir -p "$(dirname "$system_conf")"
    "${sudo_cmd[@]}" ln -s "$conf" "$system_conf"
  fi
  # munged: its key comes with the package; the socket folder may not exist without systemd.
  "${sudo_cmd[@]}" mkdir -p /run/munge /var/log/munge /var/lib/munge
  if id munge > /dev/null 2>&1; then
    "${sudo_cmd[@]}" chown munge:munge /run/munge /var/log/munge /var/lib/munge
  fi
  if ! pgrep -x munged > /dev/null; then
    "${sudo_cmd[@]}" munged --force
    touch "$dir/munged-started"  # stop ends it too
  fi
  # A cold start (-c): jobs of an earlier cluster in this folder, whose daemons were killed
  # rather than stopped, are forgotten instead of recovered.
  rm -rf "$dir/spool" && mkdir -p "$dir/spool"
  "${sudo_cmd[@]}" env SLURM_CONF="$conf" slurmctld -c -f "$conf"
  "${sudo_cmd[@]}" env SLURM_CONF="$conf" slurmd -c -f "$conf"
  for _ in $(seq 1 50); do
    if answers && SLURM_CONF=$conf sinfo -h -o %T 2>/dev/null | grep -qE "idle|mixed|alloc"; then
      echo "slurm-local: up, $(nproc) CPUs on localhost, partition debug ($conf)"
      if $for_tests; then touch "$marker"; fi
      return
    fi
    sleep 0.2
  done
  echo "$0: slurm did not come up; see $dir/log/" >&2
  exit 1
}

stop() {
  if [[ ${1:-} == --for-tests && ! -f $marker ]]; then return; fi
  # The daemons started with this config (slurmctld has a helper process of its own), then
  # munged when start started it; each given up to 5 s to end before it is killed.
  local patterns=("slurmd -c -f $conf" "slurmctld -c -f $conf")
  [[ -f $dir/munged-started ]] && patterns+=("munged --force")
  for pattern in "${patterns[@]}"; do
    "${sudo_cmd[@]}" pkill -f -- "$pattern" 2> /dev/null || true
    for _ in $(seq 1 25); do pgrep -f -- "$pattern" > /dev/null || break; sleep 0.2; done
    "${sudo_cmd[@]}" pkill -KILL -f -- "$pattern" 2> /dev/null || true
  done
  if [[ -L $system_conf && $(readlink "$system_conf") == "$conf" ]]; then
    "${sudo_cmd[@]}" rm -f "$system_conf"
  fi
  rm -rf "$dir"
  echo "slurm-local: stopped"
}

case ${1:-} in
  install) install_packages ;;
  start) shift; start "$@" ;;
  stop) shift; stop "$@" ;;
  status) answers ;;
  *) usage ;;
esac
