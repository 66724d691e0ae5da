#!/usr/bin/env bash
# The documented batch script (examples/sweep-map.sbatch) really submitted:
# a single-node Slurm started here (munged, slurmctld, slurmd with a
# generated slurm.conf and munge key in a temporary directory), sbatch on a
# tiny grid, its result compared byte for byte with the same sweep run by
# mpirun; the daemons stopped afterwards. Skipped with a message where the
# packages are missing, we are not root, or the daemons do not start.
set -u
cd "$(dirname "$0")/.."
root=$(pwd)
. tests/lib_sweep.sh
skip() { echo "ok - # SKIP Slurm: $*"; exit 0; }
for c in munged slurmctld slurmd sbatch sinfo mpicc mpirun; do
  command -v "$c" > /dev/null || skip "$c is not installed (Debian: slurm-wlm munge openmpi-bin)"
done
[ "$(id -u)" -eq 0 ] || skip "starting the daemons needs root"
make_sweep
tmp=$(mktemp -d /tmp/es-slurm.XXXXXX)
chmod 755 "$tmp"
cleanup() {
  for f in slurmd slurmctld munged; do
    [ -f "$tmp/$f.pid" ] && kill "$(cat "$tmp/$f.pid")" 2>/dev/null
  done
  sleep 0.2
  for f in slurmd slurmctld munged; do
    [ -f "$tmp/$f.pid" ] && kill -9 "$(cat "$tmp/$f.pid")" 2>/dev/null
  done
  rm -rf "$tmp"
}
trap cleanup EXIT
host=$(hostname -s)
# ports away from Slurm's defaults, so that a real installation is not disturbed
port=$((20000 + RANDOM % 20000))
mkdir -p "$tmp/state" "$tmp/spool" "$tmp/munge"
chmod 700 "$tmp/munge"
dd if=/dev/urandom of="$tmp/munge/key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge/key"
munged --force --key-file="$tmp/munge/key" --socket="$tmp/munge/sock" \
  --pid-file="$tmp/munged.pid" --log-file="$tmp/munged.log" --seed-file="$tmp/munge/seed" \
  > /dev/null 2>&1 || skip "munged did not start ($(tail -1 "$tmp/munged.log" 2>/dev/null))"
cat > "$tmp/slurm.conf" <<EOF
ClusterName=estest
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$tmp/munge/sock
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ReturnToService=2
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
MailProg=/bin/true
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP OverSubscribe=YES
EOF
export SLURM_CONF=$tmp/slurm.conf
slurmctld -i > /dev/null 2>&1 || skip "slurmctld did not start ($(tail -1 "$tmp/slurmctld.log" 2>/dev/null))"
slurmd > /dev/null 2>&1 || skip "slurmd did not start ($(tail -1 "$tmp/slurmd.log" 2>/dev/null))"
up=0
for _ in $(seq 100); do
  sinfo -h -o %T 2>/dev/null | grep -q -E '^(idle|mixed|allocated)' && { up=1; break; }
  sleep 0.1
done
[ "$up" -eq 1 ] || skip "the node did not come up ($(sinfo -h 2>&1 | head -1))"
ok "a single-node Slurm is up (node $host, $(nproc) CPUs)"

grid="--axis theta1=0:90deg:3 --axis theta2=0:90deg:2"
mkdir -p "$tmp/work/bin"
cp "$BIN/sweep" "$tmp/work/bin/"
# Submitted, then its state polled every 0.1 s: sbatch --wait learns of the
# end only at its next poll, 10 s after a job of 0.3 s.
jid=$( cd "$tmp/work" && GRID="$grid" TMAX=600 OUT="$tmp/work/slurm.h5" CKPT="$tmp/work/ck" \
  MPIRUN_FLAGS="--allow-run-as-root --oversubscribe" \
  sbatch --parsable --ntasks=2 --output="$tmp/work/job.log" "$root/examples/sweep-map.sbatch" \
  2> "$tmp/sbatch.out" )
rc=$? state=
if [ "$rc" -eq 0 ]; then
  jid=${jid%%;*}
  for _ in $(seq 600); do
    state=$(scontrol -o show job "$jid" 2>/dev/null)
    state=${state##*JobState=}; state=${state%% *}
    case $state in PENDING | CONFIGURING | RUNNING | COMPLETING | "") sleep 0.1 ;; *) break ;; esac
  done
fi
if [ "$state" = COMPLETED ] && [ -f "$tmp/work/slurm.h5" ]; then
  ok "sbatch examples/sweep-map.sbatch: job $jid completed"
else
  nok "sbatch: exit $rc, job ${jid:-?} ${state:-unknown} ($(head -c 300 "$tmp/sbatch.out"); job log: $(tail -3 "$tmp/work/job.log" 2>/dev/null))"
fi
OMP_NUM_THREADS=1 mpirun --allow-run-as-root --oversubscribe -np 2 "$BIN/sweep" -q --method dns \
  $grid --d-over-l 2.5 --tmax 600 --tile 1 -o "$tmp/mpirun.h5" > /dev/null 2>&1
if cmp -s "$tmp/work/slurm.h5" "$tmp/mpirun.h5"; then ok "the batch job's result: the same bytes as the mpirun run"
else nok "the batch job's result differs from the mpirun run"; fi
