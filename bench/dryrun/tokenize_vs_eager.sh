#!/usr/bin/env bash
# bench/dryrun/tokenize_vs_eager.sh WORK_DIR: `motiongpt tokenize` of every clip of a dry
# run's motions.h5 (bench/dryrun/run.sh made it; the quarter-size one takes a few
# minutes) against the PyTorch eager encoder on the same clips and weights, one after the
# other in this invocation, with the same thread count (all cores). Prints the CPU, both
# clips/s, their ratio, and how many clips the two give exactly the same codes.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
work=$(realpath "${1:?the work dir of a dry run}")
bin=${MOTIONGPT_BUILD_DIR:-$root/build}/bin/motiongpt
python=${PYTHON:-/usr/bin/python3}
cfg=$work/config.yaml  # the resolved config of that run
weights=$(sed -n '/^vqvae:/,/^[a-z]/s/^  weights: *//p' "$cfg" | tr -d '"' | head -1)
[ -n "$weights" ] || weights=vqvae/vqvae.safetensors
case "$weights" in /*) ;; *) weights="$work/$weights" ;; esac
threads=$(nproc)
echo "CPU: $(lscpu | sed -n 's/^Model name: *//p'), $threads cores, $threads threads each"
"$bin" tokenize "$cfg" --set run.threads="$threads" > "$work/tokenize_vs_eager.log" 2>&1
ours=$(grep -oE '[0-9.]+ clips/s ->' "$work/tokenize_vs_eager.log" | grep -oE '^[0-9.]+')
out=$("$python" "$root/bench/dryrun/eager_tokenize.py" "$work/motions.h5" "$weights" "$work/codes.h5" "$threads")
eager=$(sed -n 's/^eager_clips_per_s //p' <<< "$out")
echo "motiongpt tokenize: $ours clips/s (batches of equal-length windows)"
echo "PyTorch eager:      $eager clips/s (each clip alone)"
awk -v a="$ours" -v b="$eager" 'BEGIN { printf "ratio: %.2fx\n", a / b }'
sed -n 's/^eager_clips \([0-9]*\) same_codes \([0-9]*\)/same codes: \2 of \1 clips/p' <<< "$out"
