#!/usr/bin/env bash
# LoRA fine-tuning on a Slurm cluster: one rank per GPU, requeued on preemption and
# before the time limit, resuming bit-exactly from the newest valid checkpoint.
#
#   sbatch --nodes=2 cluster/slurm/finetune.sbatch configs/humanml3d.yaml
#   CONFIG=... RUN_DIR=... sbatch cluster/slurm/finetune.sbatch
#
# How a stop looks: Slurm sends SIGTERM to every rank (preemption with
# PreemptMode=REQUEUE, or --signal below shortly before the time limit). Each rank
# finishes its current optimizer step, rank 0 writes a checkpoint, the job step exits 0
# and the job goes back in the queue; on restart `--resume auto` continues where it
# stopped. A crashed or killed rank ends the whole step (--kill-on-bad-exit), so the job
# never hangs; the last complete checkpoint stays valid.
#SBATCH --job-name=motiongpt-finetune
#SBATCH --nodes=1
#SBATCH --ntasks-per-node=8          # one rank per GPU
#SBATCH --gpus-per-node=8
#SBATCH --cpus-per-task=8            # intra-op threads per rank
#SBATCH --time=24:00:00
#SBATCH --requeue                    # preemption / node failure -> back in the queue
#SBATCH --signal=TERM@600            # SIGTERM to the ranks 10 minutes before the limit
#SBATCH --open-mode=append           # keep the log across requeues
#SBATCH --output=%x-%j.out
set -euo pipefail

CONFIG=${1:-${CONFIG:?pass the config file as the first argument or in CONFIG}}
MOTIONGPT=${MOTIONGPT:-motiongpt}
# The run directory (finetune.output, relative to run.work_dir): adapter/ appears when done.
if [ -z "${RUN_DIR:-}" ]; then
  work=$("$MOTIONGPT" config show "$CONFIG" --section run | awk '$1 == "work_dir:" {print $2}')
  out=$("$MOTIONGPT" config show "$CONFIG" --section finetune | awk '$1 == "output:" {print $2}')
  case "$out" in /*) RUN_DIR=$out ;; *) RUN_DIR=$work/$out ;; esac
fi

echo "$(date -u +%FT%TZ) job $SLURM_JOB_ID restart ${SLURM_RESTART_COUNT:-0}: $SLURM_NNODES nodes x $SLURM_NTASKS_PER_NODE ranks"

# srun starts the ranks itself (PMIx), so SIGTERM reaches each of them directly and
# Slurm's KillWait/GraceTime — not a launcher's short timeout — bounds the save.
set +e
srun --kill-on-bad-exit=1 --mpi=pmix --cpu-bind=cores \
  "$MOTIONGPT" finetune --config "$CONFIG" --resume auto \
  --set run.device=cuda --set run.threads="$SLURM_CPUS_PER_TASK"
status=$?
set -e

if [ -d "$RUN_DIR/adapter" ]; then
  echo "fine-tuning complete: $RUN_DIR/adapter"
  exit 0
fi
if [ "$status" -eq 0 ]; then
  # Stopped by SIGTERM with a checkpoint saved (time limit): continue in a new slot.
  echo "stopped with a checkpoint; requeueing job $SLURM_JOB_ID"
  scontrol requeue "$SLURM_JOB_ID"
  exit 0
fi
echo "fine-tuning failed (exit $status); the last checkpoint in $RUN_DIR/checkpoints is intact" >&2
exit "$status"
