#!/usr/bin/env bash
# LoRA fine-tuning (or, with STAGE=evaluator-train, the evaluator's training: the other
# data-parallel recipe) on a Slurm cluster: one rank per GPU, requeued on preemption
# and before the time limit, resuming bit-exactly from the newest valid checkpoint.
#
#   sbatch --nodes=2 cluster/slurm/finetune.sbatch configs/humanml3d.yaml
#   STAGE=evaluator-train sbatch cluster/slurm/finetune.sbatch configs/kit.yaml
#   CONFIG=... sbatch cluster/slurm/finetune.sbatch
#
# How a stop looks: Slurm sends SIGTERM to every rank (preemption with
# PreemptMode=REQUEUE, or --signal below shortly before the time limit). Each rank
# finishes its current optimizer step, rank 0 writes a checkpoint, every rank exits 75
# ("stopped, checkpoint saved") and this script puts the job back in the queue; on
# restart `--resume auto` continues where it stopped. A crashed or killed rank ends the
# whole step (--kill-on-bad-exit), so the job never hangs; the last complete checkpoint
# stays valid.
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
STAGE=${STAGE:-finetune}
case "$STAGE" in
  finetune|evaluator-train) ;;
  *) echo "STAGE must be finetune or evaluator-train, got '$STAGE'" >&2; exit 2 ;;
esac

echo "$(date -u +%FT%TZ) job $SLURM_JOB_ID restart ${SLURM_RESTART_COUNT:-0}: $SLURM_NNODES nodes x $SLURM_NTASKS_PER_NODE ranks"

# srun starts the ranks itself (PMIx), so SIGTERM reaches each of them directly and
# Slurm's KillWait/GraceTime — not a launcher's short timeout — bounds the save.
set +e
srun --kill-on-bad-exit=1 --mpi=pmix --cpu-bind=cores \
  "$MOTIONGPT" "$STAGE" --config "$CONFIG" --resume auto \
  --set run.device=cuda --set run.threads="$SLURM_CPUS_PER_TASK"
status=$?
set -e

case "$status" in
  0) echo "$STAGE complete" ;;
  75) echo "stopped with a checkpoint saved; requeueing job $SLURM_JOB_ID"
      scontrol requeue "$SLURM_JOB_ID"
      status=0 ;;
  *) echo "$STAGE failed (exit $status); the last complete checkpoint is intact" >&2 ;;
esac
exit "$status"
