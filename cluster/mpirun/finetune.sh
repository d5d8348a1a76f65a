#!/usr/bin/env bash
# LoRA fine-tuning with a plain `mpirun` over the nodes of a hostfile (no scheduler).
#
#   cluster/mpirun/finetune.sh configs/humanml3d.yaml cluster/mpirun/hostfile.example
#
# Ranks = the hostfile's slots; one rank per GPU, rank r uses its node-local GPU.
# Ctrl-C / SIGTERM: every rank finishes its step, rank 0 checkpoints, exit 75. Run the
# same command again to resume (--resume auto). mpirun forwards SIGTERM to the ranks
# and kills them after odls_base_sigkill_timeout seconds (1 by default): raise it so a
# checkpoint can finish writing.
set -euo pipefail
CONFIG=${1:?config file}
HOSTFILE=${2:?hostfile}
MOTIONGPT=${MOTIONGPT:-motiongpt}
RANKS=$(awk '!/^#/ && NF { for (i = 1; i <= NF; i++) if ($i ~ /^slots=/) { split($i, a, "="); n += a[2] } } END { print n }' "$HOSTFILE")
THREADS=${THREADS:-8}

exec mpirun -np "$RANKS" --hostfile "$HOSTFILE" \
  --map-by ppr:"$(awk '!/^#/ && NF {sub("slots=", "", $2); print $2; exit}' "$HOSTFILE")":node --bind-to none \
  --mca odls_base_sigkill_timeout 120 \
  -x PATH -x LD_LIBRARY_PATH -x OMP_NUM_THREADS="$THREADS" \
  "$MOTIONGPT" finetune --config "$CONFIG" --resume auto \
  --set run.device=cuda --set run.threads="$THREADS"
