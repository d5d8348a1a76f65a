#!/usr/bin/env bash
# Configures and builds into build/ (Release with debug info, Ninja, all cores): every
# target, or only the ones named (`bash .ci/build.sh motiongpt` for the demo).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${MOTIONGPT_BUILD_DIR:-$root/build}
jobs=${MOTIONGPT_JOBS:-$(nproc)}
if [ ! -f "$build/build.ninja" ]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo
fi
targets=()
for t in "$@"; do targets+=(--target "$t"); done
cmake --build "$build" -j "$jobs" "${targets[@]}"
