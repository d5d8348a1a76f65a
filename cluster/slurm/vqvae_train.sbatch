#!/usr/bin/env bash
# VQ-VAE training on a Slurm cluster: one process on one GPU, requeued on preemption and
# before the time limit, resuming bit-exactly from the newest valid checkpoint.
#
#   sbatch cluster/slurm/vqvae_train.sbatch configs/humanml3d.yaml
#
# SIGTERM (preemption, or --signal below) ends the current step, a checkpoint is saved,
# the process exits 75 and this script requeues the job; on restart vqvae-train resumes
# (vqvae.train.resume: auto). The paper-size run is 301k steps: expect several slots.
#SBATCH --job-name=motiongpt-vqvae
#SBATCH --nodes=1
#SBATCH --ntasks=1
#SBATCH --gpus-per-task=1
#SBATCH --cpus-per-task=8
#SBATCH --time=24:00:00
#SBATCH --requeue                    # preemption / node failure -> back in the queue
#SBATCH --signal=TERM@300            # SIGTERM 5 minutes before the limit
#SBATCH --open-mode=append           # keep the log across requeues
#SBATCH --output=%x-%j.out
set -euo pipefail

CONFIG=${1:-${CONFIG:?pass the config file as the first argument or in CONFIG}}
MOTIONGPT=${MOTIONGPT:-motiongpt}

echo "$(date -u +%FT%TZ) job $SLURM_JOB_ID restart ${SLURM_RESTART_COUNT:-0}"
set +e
srun "$MOTIONGPT" vqvae-train --config "$CONFIG" --resume auto \
  --set run.device=cuda --set run.threads="$SLURM_CPUS_PER_TASK"
status=$?
set -e

case "$status" in
  0) echo "VQ-VAE training complete" ;;
  75) echo "stopped with a checkpoint saved; requeueing job $SLURM_JOB_ID"
      scontrol requeue "$SLURM_JOB_ID"
      status=0 ;;
  *) echo "VQ-VAE training failed (exit $status); the last complete checkpoint is intact" >&2 ;;
esac
exit "$status"
