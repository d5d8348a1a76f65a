#!/usr/bin/env bash
# bench/dryrun/run.sh [WORK_DIR [--set KEY=VALUE ...]]: every pipeline stage on the
# HumanML3D-sized dry-run config (configs/dryrun_humanml3d.yaml, the LLaMA tokenizer of
# ../shared/fixtures), one `pipeline run --from S --to S` per stage, so that each stage
# has its own process and peak RSS and records its stamp; then one `pipeline run` that
# must find everything up to date. Prints a markdown table: wall time, peak RSS of the
# largest process (a rank, for the stages that launch mpirun), what the stage wrote and
# its size, and the stage's own throughput line. About 40 minutes on 2 cores.
# STAGES="prepare tokenize instruct evaluate" runs only those (and no no-op run); with
# --set data.synthetic.clips_per_family=N and the other stages' files taken from a full
# run (--set vqvae.weights=..., model.dir=..., generate.adapter=...,
# evaluate.evaluator=...), that measures how a stage's memory follows the dataset size.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
work=$(realpath -m "${1:-$root/runs/dryrun}")
shift $(( $# > 0 ? 1 : 0 ))
bin=${MOTIONGPT_BUILD_DIR:-$root/build}/bin/motiongpt
fixtures=${MOTIONGPT_FIXTURES:-$root/../shared/fixtures}
tokenizer=$(realpath "$fixtures/llama/tokenizer.model")
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
cfg=(--set run.work_dir="$work" --set instruct.tokenizer="$tokenizer" "$@")
only=${STAGES:-}
mkdir -p "$work"
echo "CPU: $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores; work dir $work"

# stage | what it writes (relative to the work dir) | the log pattern of its throughput
stages=(
  "prepare|motions.h5|clips/s"
  "evaluator-train|evaluator|steps/s"
  "vqvae-train|vqvae|windows/s"
  "tokenize|codes.h5|clips/s"
  "instruct|instructions.h5|examples/s"
  "base-lm|base_lm|"
  "finetune|finetune|tokens/s"
  "generate|generate|"
  "evaluate|evaluate|answers/s"
)
echo
echo "| stage | wall | peak RSS | output | size | throughput (the stage's log) |"
echo "|---|---|---|---|---|---|"
for entry in "${stages[@]}"; do
  IFS='|' read -r stage output unit <<< "$entry"
  [ -n "$only" ] && [[ " $only " != *" $stage "* ]] && continue
  log="$work/dryrun_$stage.log"
  /usr/bin/time -f "%e %M" -o "$work/dryrun_$stage.time" \
    "$bin" pipeline run "$root/configs/dryrun_humanml3d.yaml" --from "$stage" --to "$stage" "${cfg[@]}" > "$log" 2>&1 \
    || { echo "$stage failed, see $log" >&2; tail -5 "$log" >&2; exit 1; }
  read -r wall rss_kib < "$work/dryrun_$stage.time"
  size=$(du -sh "$work/$output" | cut -f1)
  rate=""
  [ -n "$unit" ] && rate=$(grep -oE "[0-9.]+ $unit" "$log" | tail -1 || true)
  printf '| %s | %.0f s | %.0f MB | %s | %s | %s |\n' "$stage" "$wall" "$((rss_kib / 1024))" "$output" "$size" "$rate"
done
[ -n "$only" ] && exit 0
/usr/bin/time -f "%e" -o "$work/dryrun_noop.time" \
  "$bin" pipeline run "$root/configs/dryrun_humanml3d.yaml" "${cfg[@]}" > "$work/dryrun_noop.log" 2>&1
printf '\nno-op pipeline run: %s s, %s stages up to date\n' "$(cat "$work/dryrun_noop.time")" \
  "$(grep -c 'up to date, skipped' "$work/dryrun_noop.log")"
