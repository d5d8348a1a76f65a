#!/usr/bin/env bash
# bench/evaluate/ranks.sh [WORK_DIR]: the demo's evaluation on 1 and on 2 ranks of this
# machine, one after the other in the same invocation, on a finished demo run (default
# runs/demo, from `bash .ci/demo`). Prints the CPU, each run's wall time and answers/s
# (from evaluate's own progress line), the speed-up, and whether the two reports agree
# (answers exactly, scores to float rounding; docs/method.md#evaluation-on-several-ranks).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
work=$(realpath "${1:-$root/runs/demo}")
bin=${MOTIONGPT_BUILD_DIR:-$root/build}/bin/motiongpt
[ -f "$work/finetune/adapter/adapter_model.safetensors" ] || { echo "no finished demo run in $work: run bash .ci/demo first" >&2; exit 2; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
echo "CPU: $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores"
for ranks in 1 2; do
  start=$(date +%s.%N)
  "$bin" evaluate "$root/configs/demo.yaml" --set run.work_dir="$work" --set evaluate.output="bench_evaluate_${ranks}" \
    --set evaluate.ranks="$ranks" --set evaluate.report_samples=64 > "$work/bench_evaluate_${ranks}.log" 2>&1
  echo "$start $(date +%s.%N)" > "$work/bench_evaluate_${ranks}.wall"
done
python3 - "$work" <<'PY'
import re, sys
w = sys.argv[1]
wall, rate = {}, {}
for r in (1, 2):
    t0, t1 = map(float, open('%s/bench_evaluate_%d.wall' % (w, r)).read().split())
    wall[r] = t1 - t0
    rate[r] = float(re.findall(r'([0-9.]+) answers/s, took', open('%s/bench_evaluate_%d.log' % (w, r)).read())[-1])
    print('%d rank(s): %6.1f s wall, %6.1f answers/s' % (r, wall[r], rate[r]))
print('speed-up 2 ranks vs 1: %.2fx answers/s, %.2fx wall' % (rate[2] / rate[1], wall[1] / wall[2]))
PY
python3 "$root/bench/evaluate/compare_reports.py" "$work/bench_evaluate_1/report.json" "$work/bench_evaluate_2/report.json"
