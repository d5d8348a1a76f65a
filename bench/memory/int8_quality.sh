#!/usr/bin/env bash
# bench/memory/int8_quality.sh [WORK_DIR] [N]: how much int8 frozen projections change a
# real model's predictions. On a finished demo run (default runs/demo, from
# `bash .ci/demo`): its pretrained base (float32) with its fine-tuned LoRA adapter, on N
# (default 32) real examples of its val split (prompt and answer tokens, teacher-forced:
# the fine-tuning distribution). `motiongpt lm` writes the logits of every position with
# the weights as stored, as bf16 and as int8; per position the KL divergence of each from
# the stored weights' next-token distribution, and whether the argmax agrees.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
work=$(realpath "${1:-$root/runs/demo}")
n=${2:-32}
bin=${MOTIONGPT_BUILD_DIR:-$root/build}/bin/motiongpt
[ -f "$work/finetune/adapter/adapter_model.safetensors" ] || { echo "no finished demo run in $work: run bash .ci/demo first" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "CPU: $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores; model $work/base_lm + $work/finetune/adapter"
/usr/bin/python3 - "$work/instructions.h5" "$n" > "$tmp/ids.txt" <<'PY'
import sys, h5py
f = h5py.File(sys.argv[1], 'r')
tok, off = f['val/tokens'][:], f['val/offsets'][:]
for i in range(min(int(sys.argv[2]), len(off) - 1)):
    print(','.join(str(int(t)) for t in tok[off[i]:off[i + 1]]))
PY
i=0
while read -r ids; do
  for w in auto bfloat16 int8; do
    "$bin" lm --model "$work/base_lm" --adapter "$work/finetune/adapter" --ids "$ids" --dtype float32 \
      --weights "$w" --out "$tmp/$w-$i.npy" > /dev/null 2>&1
  done
  i=$((i + 1))
done < "$tmp/ids.txt"
/usr/bin/python3 - "$tmp" "$i" <<'PY'
import sys
import numpy as np
tmp, n = sys.argv[1], int(sys.argv[2])
def logp(x):
    x = x.astype(np.float64)
    x = x - x.max(-1, keepdims=True)
    return x - np.log(np.exp(x).sum(-1, keepdims=True))
for w in ('bfloat16', 'int8'):
    kl, agree, count = [], 0, 0
    for i in range(n):
        p = logp(np.load(f'{tmp}/auto-{i}.npy'))
        q = logp(np.load(f'{tmp}/{w}-{i}.npy'))
        kl.extend((np.exp(p) * (p - q)).sum(-1))
        agree += int((p.argmax(-1) == q.argmax(-1)).sum())
        count += p.shape[0]
    kl = np.array(kl)
    print(f'{w:9s} vs stored float32: {count} positions of {n} examples; KL mean {kl.mean():.2e} nats, '
          f'p99 {np.quantile(kl, 0.99):.2e}, max {kl.max():.2e}; top-1 agreement {agree / count:.4f}')
PY
