#!/usr/bin/env bash
# scripts/slurm_study.sh on a real cluster: stands up a one-node Slurm cluster
# on loopback (Debian's slurm-wlm and munge, a private slurm.conf, its own
# ports and state), submits a four-run study as an array of three shards plus
# the dependent merge job, checks the merged output equals the study run
# whole, and stops every daemon it started, also when it fails.
#   tests/scripts/slurm_study_test.sh MFSTUDY
set -euo pipefail
if [ "$(id -u)" != 0 ] || ! command -v slurmctld >/dev/null ||
   ! command -v munged >/dev/null; then
  echo "SKIP: needs root and the slurm-wlm and munge packages"; exit 77
fi
export MFSTUDY=$1
WORK=$(mktemp -d)
chmod 755 "$WORK"
here=$(cd "$(dirname "$0")" && pwd)
MUNGE_PID= CTLD_PID= SLURMD_PID=
cleanup() {
  if [ -n "$CTLD_PID$SLURMD_PID" ]; then
    scontrol shutdown >/dev/null 2>&1 || true
    for _ in $(seq 50); do
      kill -0 $CTLD_PID $SLURMD_PID 2>/dev/null || break; sleep 0.1
    done
    for p in $CTLD_PID $SLURMD_PID; do kill "$p" 2>/dev/null || true; done
  fi
  if [ -n "$MUNGE_PID" ]; then kill "$MUNGE_PID" 2>/dev/null || true; fi
  rm -rf "$WORK"
}
trap cleanup EXIT
waitfile() {
  for _ in $(seq 100); do [ -s "$1" ] && return 0; sleep 0.1; done
  echo "no $1" >&2; return 1
}

# munge: the package's key, the system socket; started only if not running.
if [ ! -s /etc/munge/munge.key ]; then
  /usr/sbin/mungekey --create --keyfile=/etc/munge/munge.key
  chown munge:munge /etc/munge/munge.key; chmod 0400 /etc/munge/munge.key
fi
install -d -o munge -g munge -m 0755 /run/munge
if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
  rm -f /run/munge/munged.pid
  runuser -u munge -- /usr/sbin/munged
  waitfile /run/munge/munged.pid
  MUNGE_PID=$(cat /run/munge/munged.pid)
fi
munge -n | unmunge >/dev/null

# A private cluster: its own config, state, pid files, logs and ports, so a
# machine's own Slurm, if any, is not touched.
S=$WORK/slurm
mkdir -p "$S/ctld" "$S/d" "$S/log"
export SLURM_CONF=$S/slurm.conf
MEM=$(($(awk '/MemTotal/{print $2}' /proc/meminfo) / 1024 - 512))
NCPU=$(nproc)
cat > "$SLURM_CONF" <<CONF
ClusterName=mfstudytest
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
SlurmctldPort=16817
SlurmdPort=16818
StateSaveLocation=$S/ctld
SlurmdSpoolDir=$S/d
SlurmctldPidFile=$S/slurmctld.pid
SlurmdPidFile=$S/slurmd.pid
SlurmctldLogFile=$S/log/slurmctld.log
SlurmdLogFile=$S/log/slurmd.log
MailProg=/bin/true
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/backfill
SchedulerParameters=batch_sched_delay=0
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$NCPU Sockets=1 CoresPerSocket=$NCPU ThreadsPerCore=1 RealMemory=$MEM State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -f "$SLURM_CONF"
waitfile "$S/slurmctld.pid"; CTLD_PID=$(cat "$S/slurmctld.pid")
slurmd -f "$SLURM_CONF" -N localhost
waitfile "$S/slurmd.pid"; SLURMD_PID=$(cat "$S/slurmd.pid")
for _ in $(seq 100); do
  [ "$(sinfo -h -n localhost -o %t 2>/dev/null)" = idle ] && break; sleep 0.1
done
[ "$(sinfo -h -n localhost -o %t)" = idle ] || {
  echo "the node did not come up"; cat "$S"/log/*; exit 1; }

source "$here/sharded_study.sh"
make_study
read -r array merge < <(bash "$here/../../scripts/slurm_study.sh" \
  "$WORK/study.json" "$WORK/merged" 3)
for _ in $(seq 1500); do  # at most 300 s
  squeue -h -j "$array,$merge" 2>/dev/null | grep -q . || break; sleep 0.2
done
if squeue -h -j "$array,$merge" 2>/dev/null | grep -q .; then
  echo "the jobs did not finish"; squeue; exit 1
fi
for job in "$array" "$merge"; do
  scontrol show job "$job" | grep -o ' ExitCode=[0-9:]*' | sort | uniq -c
done
if [ "$(scontrol show job "$merge" | grep -o ' ExitCode=[0-9:]*')" != " ExitCode=0:0" ]; then
  cat "$WORK"/merged.shards/slurm-*.log; exit 1
fi
# Each array task ran its own shard, the one its task id names.
for k in 1 2 3; do
  [ "$(jq -c .shard "$WORK/merged.shards/shard-$k/results.json")" = "{\"k\":$k,\"n\":3}" ]
done
expect_equal_to_whole "$WORK/merged"
echo "slurm_study_test: the array's shards, merged by the dependent job, equal the whole study"
