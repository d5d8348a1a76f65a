#!/usr/bin/env bash
# The evaluation (`motiongpt evaluate`) on a Slurm cluster: one rank per GPU, the ranks
# sharing the prompts, requeued on preemption and before the time limit, continuing
# from the repeats it has finished.
#
#   sbatch --nodes=4 cluster/slurm/evaluate.sbatch configs/humanml3d.yaml
#   CONFIG=... sbatch cluster/slurm/evaluate.sbatch
#
# How a stop looks: Slurm sends SIGTERM to every rank. The ranks finish the chunk of
# prompts they are answering (evaluate asks between chunks of 64 prompts; all ranks
# agree on the stop), every rank exits 75 and this script puts the job back in the
# queue. Each finished repeat (and each task's MultiModality generations) was written by
# rank 0 to <work_dir>/<evaluate.output>/partial/ when it ended; on restart the same
# command reads them instead of generating them again, and the report equals the one of
# an uninterrupted run. Stored parts of other settings or inputs are generated again.
#SBATCH --job-name=motiongpt-evaluate
#SBATCH --nodes=1
#SBATCH --ntasks-per-node=8          # one rank per GPU
#SBATCH --gpus-per-node=8
#SBATCH --cpus-per-task=8            # intra-op threads per rank
#SBATCH --time=24:00:00
#SBATCH --requeue                    # preemption / node failure -> back in the queue
#SBATCH --signal=TERM@300            # SIGTERM to the ranks 5 minutes before the limit
#SBATCH --open-mode=append           # keep the log across requeues
#SBATCH --output=%x-%j.out
set -euo pipefail

CONFIG=${1:-${CONFIG:?pass the config file as the first argument or in CONFIG}}
MOTIONGPT=${MOTIONGPT:-motiongpt}

echo "$(date -u +%FT%TZ) job $SLURM_JOB_ID restart ${SLURM_RESTART_COUNT:-0}: $SLURM_NNODES nodes x $SLURM_NTASKS_PER_NODE ranks"

set +e
srun --kill-on-bad-exit=1 --mpi=pmix --cpu-bind=cores \
  "$MOTIONGPT" evaluate --config "$CONFIG" \
  --set run.device=cuda --set run.threads="$SLURM_CPUS_PER_TASK"
status=$?
set -e

case "$status" in
  0) echo "evaluate complete" ;;
  75) echo "stopped between chunks of prompts, finished repeats kept; requeueing job $SLURM_JOB_ID"
      scontrol requeue "$SLURM_JOB_ID"
      status=0 ;;
  *) echo "evaluate failed (exit $status); the finished repeats are kept for the next run" >&2 ;;
esac
exit "$status"
