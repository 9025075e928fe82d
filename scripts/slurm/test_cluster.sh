#!/usr/bin/env bash
# The cluster test (make test-cluster): a single-node Slurm on this machine (Debian's slurmctld,
# slurmd and munge, configured as ../shared/docs/platform-notes.md measured: no systemd, no
# cgroups, state in a scratch folder), the three jobs of submit.sh on a small generated
# dataset, and the merged results compared with the unsharded run's, row for row (the time
# column aside), and the evaluation report with its report. Stops the daemons it started by
# their PIDs, whatever happens.
#   scripts/slurm/test_cluster.sh LCHF_BIN SCRATCH_DIR
set -euo pipefail
lchf=$(readlink -f "$1")
scratch=$2
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$scratch"
mkdir -p "$scratch"/{state,spool,log,run}
scratch=$(readlink -f "$scratch")
for tool in slurmctld slurmd sbatch squeue sinfo munged; do
  command -v "$tool" > /dev/null || { echo "test_cluster: $tool is missing (scripts/install-deps.sh --cluster installs it)" >&2; exit 2; }
done

# The daemons' PIDs, read from their pid files as soon as they are up; stopped by them on exit
# (TERM, then KILL for whatever is still there after 10 s).
pids=()
remember() { [ -f "$1" ] && pids+=("$(cat "$1")"); return 0; }
stop() {
  for pid_file in "$scratch/run/slurmd.pid" "$scratch/run/slurmctld.pid" "$scratch/run/munged.pid"; do remember "$pid_file"; done
  [ ${#pids[@]} -eq 0 ] && return
  kill "${pids[@]}" 2> /dev/null || true
  for _ in $(seq 100); do
    alive=0
    for pid in "${pids[@]}"; do kill -0 "$pid" 2> /dev/null && alive=1; done
    [ "$alive" = 0 ] && return
    sleep 0.1
  done
  kill -9 "${pids[@]}" 2> /dev/null || true
}
trap stop EXIT

# munge: our own socket, key and pid file, so a munged of the machine is not touched.
key=$scratch/munge.key
if [ -f /etc/munge/munge.key ]; then cp /etc/munge/munge.key "$key"; else mungekey -c -k "$key"; fi
chmod 600 "$key"
socket=$scratch/run/munge.socket
munged --force --key-file "$key" --socket "$socket" --pid-file "$scratch/run/munged.pid" \
  --log-file "$scratch/log/munged.log" --seed-file "$scratch/state/munge.seed"
for _ in $(seq 50); do [ -S "$socket" ] && break; sleep 0.1; done

host=$(hostname -s)
memory=$(( $(free -m | awk '/^Mem:/ { print $2 }') * 9 / 10 ))
conf=$scratch/slurm.conf
cat > "$conf" <<CONF
ClusterName=lchf-test
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
SlurmctldPort=16817
SlurmdPort=16818
StateSaveLocation=$scratch/state
SlurmdSpoolDir=$scratch/spool
SlurmctldPidFile=$scratch/run/slurmctld.pid
SlurmdPidFile=$scratch/run/slurmd.pid
SlurmctldLogFile=$scratch/log/slurmctld.log
SlurmdLogFile=$scratch/log/slurmd.log
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
NodeName=$host CPUs=$(nproc) RealMemory=$memory State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$conf
slurmctld -f "$conf"
slurmd -f "$conf"
for _ in $(seq 100); do
  state=$(sinfo -h -o %T 2> /dev/null | head -1 || true)
  [ "$state" = idle ] && break
  sleep 0.2
done
[ "$state" = idle ] || { echo "test_cluster: the node did not come up (state '$state'); see $scratch/log" >&2; exit 1; }
echo "test_cluster: single-node Slurm up ($host, $(nproc) CPUs)"

# The data: two bundled objects, six frames; quick forests.
"$lchf" synth --out "$scratch/set" --objects 1 2 --scenes 1 --frames 6 --instances 1 --distractors 2 --seed 3 > /dev/null 2>&1
train_args="--trees 2 --level 1 --stride 12 --background-frames 0"
detect_args="--preset fast"

# The unsharded run, here (timed: the closing figure is the cluster's wall time against it).
local_start=$(date +%s%3N)
mkdir -p "$scratch/local/forests"
for obj in 1 2; do
  # shellcheck disable=SC2086
  "$lchf" train --dataset "$scratch/set" --obj-id $obj --out "$scratch/local/forests/obj_$obj.lchf" $train_args > /dev/null 2>&1
done
# shellcheck disable=SC2086
"$lchf" detect --dataset "$scratch/set" --forest "$scratch/local/forests/obj_1.lchf" --forest "$scratch/local/forests/obj_2.lchf" \
  $detect_args --out "$scratch/local/results.csv" > /dev/null 2>&1
"$lchf" eval --dataset "$scratch/set" --results "$scratch/local/results.csv" --out "$scratch/local/report" > "$scratch/local/eval.txt"

local_ms=$(( $(date +%s%3N) - local_start ))

# The same on the cluster, in three shards.
cluster_start=$(date +%s%3N)
mapfile -t jobs < <("$here/submit.sh" --lchf "$lchf" --train-set "$scratch/set" --dataset "$scratch/set" --objects "1 2" \
  --shards 3 --work "$scratch/cluster" --cpus 1 --train-args "$train_args" --detect-args "$detect_args")
echo "test_cluster: submitted train ${jobs[0]}, detect ${jobs[1]}, merge ${jobs[2]}"
for _ in $(seq 600); do
  [ -z "$(squeue -h -j "${jobs[0]},${jobs[1]},${jobs[2]}" 2> /dev/null)" ] && break
  sleep 1
done
if [ -n "$(squeue -h -j "${jobs[0]},${jobs[1]},${jobs[2]}" 2> /dev/null)" ]; then
  echo "test_cluster: the jobs did not finish in 10 minutes" >&2; squeue >&2; exit 1
fi

cluster_ms=$(( $(date +%s%3N) - cluster_start ))
echo "test_cluster: wall time unsharded here $(( local_ms / 1000 )).$(( local_ms % 1000 / 100 )) s, on the cluster $(( cluster_ms / 1000 )).$(( cluster_ms % 1000 / 100 )) s (2 training tasks, 3 detection shards, the merge; 1 CPU each, polled every second)"

fail=0
for obj in 1 2; do
  cmp -s "$scratch/local/forests/obj_$obj.lchf" "$scratch/cluster/forests/obj_$obj.lchf" ||
    { echo "test_cluster: the cluster's forest of object $obj differs from the local one" >&2; fail=1; }
done
ls "$scratch/cluster/parts/part_1.csv" "$scratch/cluster/parts/part_2.csv" "$scratch/cluster/parts/part_3.csv" > /dev/null ||
  { echo "test_cluster: a detection shard wrote nothing" >&2; fail=1; }
if [ ! -f "$scratch/cluster/results.csv" ]; then
  echo "test_cluster: no merged results; the jobs' logs:" >&2; tail -n 5 "$scratch"/cluster/*.log >&2; exit 1
fi
without_time() { sed 's/,[^,]*$//' "$1"; }
if ! diff <(without_time "$scratch/local/results.csv") <(without_time "$scratch/cluster/results.csv") > "$scratch/diff.txt"; then
  echo "test_cluster: the merged results differ from the unsharded run's:" >&2; head "$scratch/diff.txt" >&2; fail=1
fi
# The report's figures (the lines naming its files and the frames' times aside).
figures() { grep -v -e "s per image" -e "written to" "$1"; }
if ! diff <(figures "$scratch/local/eval.txt") <(figures "$scratch/cluster/eval.txt") > "$scratch/eval-diff.txt"; then
  echo "test_cluster: the evaluation differs:" >&2; head "$scratch/eval-diff.txt" >&2; fail=1
fi
rows=$(( $(wc -l < "$scratch/local/results.csv") - 1 ))
[ "$fail" = 0 ] && echo "test_cluster: passed: 3 shards merged into the unsharded run's $rows detections, same evaluation"
exit "$fail"
