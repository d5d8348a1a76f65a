#!/usr/bin/env bash
# bench/gpu/run_gpu_checks.sh [--cpu-dry-run] — the CUDA path's checks, in one command
# for the GPU machine (bench/README.md#gpu-the-cuda-path):
#   bash bench/gpu/run_gpu_checks.sh          with `.gpu` carried (bench/gpu/carry_debs.sh)
#   bash bench/gpu/run_gpu_checks.sh --cpu-dry-run    here: the same flow on Debian's
#       libtorch, device cpu, a tiny LLaMA; the transformers + peft half is reported as
#       not run where those packages are missing (never imitated)
# Phases (each one's wall time is printed and kept in the summary): unpack the carried
# .debs into a prefix under /tmp, configure against the Python environment's libtorch
# (torch.utils.cmake_prefix_path), build only what runs, check the programs' libraries,
# write the random LLaMA-7B-shaped checkpoint once, run gpu_check (C++), run
# hf_reference.py (transformers + peft on the same GPU), the VQ-VAE step both ways, and
# write summary.md + summary.json (+ the JSON of each side and this log) to $OUT, or to
# ./gpu_out when OUT is unset.
# Environment (defaults in brackets):
#   MG_GPU_LAYERS [32]       decoder layers of the 7B shape (fewer: faster to write; said so)
#   MG_GPU_TIER [full]       full: the default configure, gpu_check + bench_vqvae (falls back
#                            to `check` if it fails); check: -DMOTIONGPT_GPU_CHECK_ONLY=ON
#   MG_GPU_CLI [0]           1: also build the whole CLI (`motiongpt`) and run --version
#   MG_GPU_ITERS [10]        timed LoRA fwd+bwd steps per side (after 2 warm-ups)
#   MG_GPU_GEN [128]         new tokens of the generation timing
#   MG_GPU_WORK [/tmp/mg_gpu]   checkpoint, prefix and intermediate files
#   MG_GPU_JOBS [nproc]      build jobs
#   MG_GPU_BUDGET_S [450]    optional phases are skipped once this much time has gone
#   MG_GPU_DRY_RUN [0]       1: as --cpu-dry-run
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$root"
dry=${MG_GPU_DRY_RUN:-0}
for a in "$@"; do
  case $a in
    --cpu-dry-run) dry=1 ;;
    *) echo "usage: bash bench/gpu/run_gpu_checks.sh [--cpu-dry-run]" >&2; exit 2 ;;
  esac
done
start=$(date +%s)
budget=${MG_GPU_BUDGET_S:-450}
outdir=${OUT:-$root/gpu_out}
if [ -z "${OUT:-}" ]; then
  ex=$(git rev-parse --git-path info/exclude 2>/dev/null || true)
  if [ -n "$ex" ]; then
    mkdir -p "$(dirname "$ex")"
    grep -qxF '/gpu_out/' "$ex" 2>/dev/null || echo '/gpu_out/' >>"$ex"
  fi
fi
work=${MG_GPU_WORK:-/tmp/mg_gpu}
[ "$dry" = 1 ] && work=${MG_GPU_WORK:-/tmp/mg_gpu_dry}
prefix=$work/prefix
lib=$prefix/usr/lib/x86_64-linux-gnu
libpath=$lib:$prefix/lib/x86_64-linux-gnu  # Debian 12 keeps some libraries in /lib (zlib, libnl, ...)
mkdir -p "$outdir" "$work"
rm -f "$work/phases.tsv" "$work/hf.json" "$work/vqvae_cpp.txt" "$work/vqvae_py.json"
(cd "$outdir" && rm -f summary.md summary.json log.txt cpp.json hf.json vqvae_cpp.txt build_tail.txt)
rm -rf "$work/cpp"
exec > >(tee "$outdir/log.txt") 2>&1
tee_pid=$!

tier=${MG_GPU_TIER:-full}
layers=${MG_GPU_LAYERS:-32}
iters=${MG_GPU_ITERS:-10}
gen=${MG_GPU_GEN:-128}
jobs=${MG_GPU_JOBS:-$(nproc)}
notes=()
if [ "$dry" = 1 ]; then
  device=cpu
  mode="CPU dry run (Debian's libtorch, device cpu, tiny LLaMA: 2 layers, H 64, I 176, 4 heads, V 512)"
  shape=(--layers 2 --hidden 64 --intermediate 176 --heads 4 --vocab 512)
  iters=${MG_GPU_ITERS:-3}
  gen=${MG_GPU_GEN:-16}
  vq=(--steps 1 --batch 4 --clips 2)
else
  device=cuda
  mode="GPU run (device cuda, bf16)"
  shape=(--layers "$layers")
  vq=(--steps 10 --batch 32 --clips 20)
  [ "$layers" != 32 ] && notes+=("LLaMA-7B's shape with $layers decoder layers instead of 32 (MG_GPU_LAYERS)")
fi

elapsed() { echo $(($(date +%s) - start)); }
# phase NAME fatal|optional CMD...: runs CMD, prints and records its wall time.
phase() {
  local name=$1 kind=$2 t0 rc
  shift 2
  echo
  echo "== phase $name ($(elapsed) s into the run)"
  t0=$(date +%s.%N)
  set +e
  "$@"
  rc=$?
  set -e
  local secs
  secs=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
  local status=ok
  [ $rc -ne 0 ] && status="failed (exit $rc)"
  printf '%s\t%s\t%s\n' "$name" "$secs" "$status" >>"$work/phases.tsv"
  echo "== phase $name: $secs s, $status"
  summarize  # $OUT holds the summary so far, should the run be cut off
  if [ $rc -ne 0 ] && [ "$kind" = fatal ]; then
    echo "run_gpu_checks: phase $name failed; stopping (the summary holds what ran)"
    exit $rc
  fi
  return 0
}
skip() {
  printf '%s\t0\tskipped: %s\n' "$1" "$2" >>"$work/phases.tsv"
  echo "== phase $1: skipped ($2)"
}
write_meta() {
  M_MACHINE=${machine:-?} M_MODE=$mode M_TORCH=${torch_version:-?} M_MODEL=${model_desc:-?} \
    M_REFERENCE=${reference:-} M_TIER=$tier M_NOTES=$(printf '%s\n' "${notes[@]+"${notes[@]}"}") \
    "$PY" -c 'import json, os, sys
e = os.environ
json.dump({"machine": e["M_MACHINE"], "mode": e["M_MODE"], "torch": e["M_TORCH"], "model": e["M_MODEL"],
           "reference": e["M_REFERENCE"], "tier": e["M_TIER"],
           "notes": [l for l in e["M_NOTES"].splitlines() if l]}, open(sys.argv[1], "w"), indent=2)' "$work/meta.json"
}
summarize() {
  [ -n "${PY:-}" ] || return 0
  write_meta
  "$PY" bench/gpu/hf_reference.py summary "$outdir" "$work" >/dev/null || echo "run_gpu_checks: the summary failed"
  local f
  for f in cpp/cpp.json hf.json vqvae_cpp.txt; do
    if [ -f "$work/$f" ]; then cp "$work/$f" "$outdir/"; fi
  done
  if [ -f "$work/build.log" ]; then tail -c 60000 "$work/build.log" >"$outdir/build_tail.txt"; fi
  return 0
}
finish() {
  local rc=$?
  set +e
  if [ -n "${PY:-}" ]; then
    summarize
    echo
    cat "$outdir/summary.md"
  fi
  echo "run_gpu_checks: $(elapsed) s in all, exit $rc; files in $outdir"
  exec >&- 2>&-
  wait "$tee_pid" 2>/dev/null
  exit $rc
}
trap finish EXIT
trap 'exit 143' TERM INT

# --- the machine ------------------------------------------------------------------------
PY=
for p in python3 /usr/bin/python3; do
  if command -v "$p" >/dev/null && "$p" -c 'import torch' 2>/dev/null; then PY=$(command -v "$p"); break; fi
done
if [ -z "$PY" ]; then echo "run_gpu_checks: no python3 with torch found"; exit 2; fi
probe_rc=0
probe=$("$PY" bench/gpu/hf_reference.py probe) || probe_rc=$?
env_info() {
  uname -srm
  grep -m1 PRETTY_NAME /etc/os-release || true
  echo "CPU: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //'), $(nproc) cores"
  command -v nvidia-smi >/dev/null && nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader || echo "no nvidia-smi"
  echo "python: $PY"
  echo "reference stack: $probe"
  local inc
  inc=$("$PY" -c 'import os, torch; print(os.path.join(os.path.dirname(torch.__file__), "include"))')
  echo "libtorch headers: $inc (bundled fmt: $([ -d "$inc/fmt" ] && echo yes || echo no); <torch/torch.h> includes fmt: $(echo '#include <torch/torch.h>' | c++ -std=c++17 -E -x c++ -I"$inc" -I"$inc/torch/csrc/api/include" - 2>/dev/null | grep -c '/fmt/' || true) lines)"
  echo "c++: $(command -v c++ || echo missing) $(c++ --version 2>/dev/null | head -1)"
  echo "cmake: $(cmake --version | head -1); ninja: $(ninja --version)"
  command -v nvcc >/dev/null && nvcc --version | tail -1 || echo "no nvcc on PATH"
  df -h "$work" | tail -1
}
phase environment fatal env_info
torch_version=$("$PY" -c 'import torch; print(torch.__version__)')
if [ "$dry" = 1 ]; then
  machine="$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //') ($(nproc) cores), no GPU"
else
  machine=$(nvidia-smi --query-gpu=name,memory.total --format=csv,noheader 2>/dev/null | head -1 || echo "GPU unknown")
  machine="$machine; $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //'), $(nproc) cores"
fi
torch_cmake=$("$PY" -c 'import torch; print(torch.utils.cmake_prefix_path)')
if [ ! -f "$torch_cmake/Torch/TorchConfig.cmake" ]; then
  echo "run_gpu_checks: $torch_cmake has no Torch/TorchConfig.cmake: CMake's own search finds libtorch"
  torch_cmake=
fi

# Known obstacles to a libtorch 2.x build, caught before minutes of building.
preflight() {
  local v rc=0
  v=$("$PY" -c 'import torch; print(".".join(torch.__version__.split("+")[0].split(".")[:2]))')
  echo "libtorch $v, C++11 ABI: $("$PY" -c 'import torch; print(torch._C._GLIBCXX_USE_CXX11_ABI)')"
  if [ "$(printf '%s\n2.13\n' "$v" | sort -V | head -1)" = 2.13 ]; then
    echo "libtorch >= 2.13 wants C++20 from its users; the project builds as C++17 (CMAKE_CXX_STANDARD)"
    rc=2
  fi
  return $rc
}
phase preflight fatal preflight

# --- the carried packages ---------------------------------------------------------------
unpack() {
  local debs=("$root"/.gpu/debs/*.deb)
  if [ ! -e "${debs[0]}" ]; then
    echo "no .gpu/debs/*.deb: run 'bash bench/gpu/carry_debs.sh' on the development machine and carry .gpu"
    return 2
  fi
  rm -rf "$prefix"
  mkdir -p "$prefix/bin"
  for f in "${debs[@]}"; do dpkg -x "$f" "$prefix"; done
  # links to absolute paths (zlib1g-dev's libz.so -> /lib/...) must stay inside the prefix
  local l
  while IFS= read -r -d '' l; do
    ln -sfn "$prefix$(readlink "$l")" "$l"
  done < <(find "$prefix" -type l -lname '/*' -print0)
  # pkg-config files name /usr: point them into the prefix
  grep -rlZ '=/usr' "$prefix/usr/lib/x86_64-linux-gnu/pkgconfig" "$prefix/usr/share/pkgconfig" 2>/dev/null |
    xargs -0 -r sed -i "s|=/usr|=$prefix/usr|g"
  # the carried pkgconf, seeing only the prefix's .pc files
  cat >"$prefix/bin/pkg-config" <<EOF
#!/bin/sh
export LD_LIBRARY_PATH="$libpath\${LD_LIBRARY_PATH:+:\$LD_LIBRARY_PATH}"
export PKG_CONFIG_LIBDIR="$lib/pkgconfig:$prefix/usr/share/pkgconfig"
exec "$prefix/usr/bin/pkgconf" "\$@"
EOF
  chmod +x "$prefix/bin/pkg-config"
  "$prefix/bin/pkg-config" --modversion libzip
  echo "$(ls "${debs[@]}" | wc -l) packages unpacked into $prefix ($(du -sh "$prefix" | cut -f1))"
}
phase unpack fatal unpack

# --- configure and build ----------------------------------------------------------------
bdir=
configure() {
  local t=$1
  bdir=$root/build-gpu/$t
  local args=(-S "$root" -B "$bdir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo
    -DMOTIONGPT_BUILD_TESTS=OFF -DMOTIONGPT_BUILD_BENCH=ON
    "-DCMAKE_PREFIX_PATH=$prefix/usr${torch_cmake:+;$torch_cmake}"
    "-DPKG_CONFIG_EXECUTABLE=$prefix/bin/pkg-config"
    "-DOPENSSL_ROOT_DIR=$prefix/usr" "-DZLIB_ROOT=$prefix/usr"
    # Debian keeps OpenSSL's configuration header in the multiarch include folder
    "-DCMAKE_C_FLAGS=-isystem $prefix/usr/include/x86_64-linux-gnu"
    "-DCMAKE_CXX_FLAGS=-isystem $prefix/usr/include/x86_64-linux-gnu"
    # the carried libraries' own dependencies, found at link time
    "-DCMAKE_EXE_LINKER_FLAGS=-Wl,-rpath-link,$libpath" "-DCMAKE_SHARED_LINKER_FLAGS=-Wl,-rpath-link,$libpath"
    -DCMAKE_POLICY_VERSION_MINIMUM=3.5 -DCMAKE_EXPORT_COMPILE_COMMANDS=ON)
  if command -v nvcc >/dev/null; then args+=("-DCUDAToolkit_ROOT=$(dirname "$(dirname "$(command -v nvcc)")")"); fi
  if [ "$t" = check ]; then
    args+=(-DMOTIONGPT_GPU_CHECK_ONLY=ON)
  else
    args+=(-DMOTIONGPT_GPU_CHECK_ONLY=OFF
      # no compiler wrappers (nor, here, the system's): the carried headers and libraries
      "-DHDF5_ROOT=$lib/hdf5/serial" -DHDF5_NO_FIND_PACKAGE_CONFIG_FILE=ON
      -DMPI_SKIP_COMPILER_WRAPPER=ON -DMPI_C_SKIP_MPICXX=ON
      "-DMPI_C_HEADER_DIR=$lib/openmpi/include" -DMPI_C_LIB_NAMES=mpi "-DMPI_mpi_LIBRARY=$lib/openmpi/lib/libmpi.so"
      "-DSENTENCEPIECE_LIB=$lib/libsentencepiece.so" "-DSENTENCEPIECE_TRAIN_LIB=$lib/libsentencepiece_train.so"
      "-DSENTENCEPIECE_INCLUDE=$prefix/usr/include")
  fi
  rm -f "$bdir/CMakeCache.txt"  # found paths are cached: look again, in this prefix (objects stay)
  LD_LIBRARY_PATH="$libpath${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" cmake "${args[@]}" >"$work/configure_$t.log" 2>&1
  local rc=$?
  grep -E '^-- (Found|Checking for module|  Found)|Torch|CUDA|MPI|HDF5|Error|error' "$work/configure_$t.log" | head -40
  grep -E '^(Torch|spdlog|fmt|yaml-cpp)_DIR:|^SENTENCEPIECE_LIB:|^HDF5_C_INCLUDE_DIR:|^MPI_C_HEADER_DIR:|^CMAKE_CXX_COMPILER:' \
    "$bdir/CMakeCache.txt" 2>/dev/null || true
  [ $rc -ne 0 ] && tail -40 "$work/configure_$t.log"
  return $rc
}
targets=(gpu_check)
if [ "$tier" = full ]; then
  set +e
  phase configure optional configure full
  set -e
  if ! tail -1 "$work/phases.tsv" | grep -q $'\tok$'; then
    notes+=("the full configure failed (configure_full.log); built the check tier only: no VQ-VAE row")
    tier=check
  fi
fi
if [ "$tier" = check ]; then
  phase configure-check fatal configure check
else
  targets+=(bench_vqvae)
  [ "${MG_GPU_CLI:-0}" = 1 ] && targets+=(motiongpt)
fi
bdir=$root/build-gpu/$tier
build() {
  ninja -C "$bdir" -j "$jobs" "${targets[@]}" >"$work/build.log" 2>&1
  local rc=$?
  grep -E 'warning|error' "$work/build.log" | head -20
  tail -3 "$work/build.log"
  return $rc
}
phase build fatal build
grep -o 'isystem [^ ]*' "$bdir/compile_commands.json" | sort | uniq -c | head -5 || true

# Libraries: every one the programs load must resolve (ldd, with the prefix on the path),
# and the carried ones may lean on the system only for what carry_debs.sh assumes there.
assumed_sonames=" libc.so.6 libm.so.6 libpthread.so.0 libdl.so.2 librt.so.1 libresolv.so.2 libutil.so.1
 ld-linux-x86-64.so.2 libgcc_s.so.1 libstdc++.so.6 libzstd.so.1 liblzma.so.5 libbz2.so.1.0 libcrypt.so.1
 libselinux.so.1 libpcre2-8.so.0 libtinfo.so.6 libidn2.so.0 libgmp.so.10 libffi.so.8 libsystemd.so.0
 libudev.so.1 libcap.so.2 libgcrypt.so.20 libgpg-error.so.0 liblz4.so.1 libuuid.so.1 libblkid.so.1
 libmount.so.1 libaudit.so.1 libcap-ng.so.0 linux-vdso.so.1 "
assumed_sonames=" $(echo $assumed_sonames) "
libcheck() {
  local bins=("$bdir/bench/gpu/gpu_check") bad=0
  [ -x "$bdir/bench/vqvae/bench_vqvae" ] && bins+=("$bdir/bench/vqvae/bench_vqvae")
  [ -e "$bdir/bin/libmotiongpt_cli.so" ] && bins+=("$bdir/bin/libmotiongpt_cli.so")
  for b in "${bins[@]}"; do
    local out
    out=$(LD_LIBRARY_PATH="$libpath${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" ldd "$b")
    if grep -q 'not found' <<<"$out"; then
      echo "$b: missing libraries:"; grep 'not found' <<<"$out"; bad=1
    fi
    local carried
    carried=$(awk -v p="$prefix/" '$3 ~ "^"p {print $1}' <<<"$out" | sort -u | tr '\n' ' ')
    echo "$(basename "$b"): from the carried packages: ${carried:-none}"
    # what the carried libraries take from the system, outside the assumed set
    for l in $(awk -v p="$prefix/" '$3 ~ "^"p {print $3}' <<<"$out" | sort -u); do
      while read -r so path; do
        case $path in "$prefix"/*) continue ;; esac
        case "$assumed_sonames" in *" $so "*) continue ;; esac
        echo "  $(basename "$l") takes $so from $path: not carried and not assumed"; bad=1
      done < <(LD_LIBRARY_PATH="$libpath" ldd "$l" | awk '$2 == "=>" && $3 ~ /^\// {print $1, $3}')
    done
  done
  return $bad
}
phase libraries fatal libcheck
# The C++ programs run with the carried libraries on their path; the Python ones without.
cpp_path="$libpath${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
run_cpp() { LD_LIBRARY_PATH="$cpp_path" "$@"; }

# --- the checkpoint and the C++ side ----------------------------------------------------
model=$work/model
gpu_check=$bdir/bench/gpu/gpu_check
phase checkpoint fatal run_cpp "$gpu_check" write "$model" "${shape[@]}"
model_desc=$("$PY" -c "
import json; c = json.load(open('$model/config.json'))
print('random LLaMA in the HF layout, %d layers, H %d, I %d, %d heads, V %d, bf16' % (c['num_hidden_layers'],
      c['hidden_size'], c['intermediate_size'], c['num_attention_heads'], c['vocab_size']))")
phase cpp fatal run_cpp "$gpu_check" run "$model" "$work/cpp" --device "$device" --dtype bfloat16 \
  --seq 128 --iters "$iters" --warmup 2 --prompt 32 --decode 32 --gen "$gen"

# --- the reference side -----------------------------------------------------------------
if [ "$probe_rc" = 0 ]; then
  reference="transformers + peft on the same device"
  phase reference optional env PYTHONUNBUFFERED=1 "$PY" bench/gpu/hf_reference.py llama "$model" "$work/cpp" \
    "$work/hf.json" --device "$device" --iters "$iters" --warmup 2 --gen "$gen"
else
  reference="transformers/peft/CUDA not available on this machine: the comparison was not run"
  echo "run_gpu_checks: $reference (probe: $probe)"
  skip reference "transformers/peft/CUDA missing"
  phase reference-selftest optional "$PY" bench/gpu/hf_reference.py selftest "$work/cpp"
fi

# --- the VQ-VAE step, C++ against bench/vqvae's PyTorch reference ------------------------
if [ -x "$bdir/bench/vqvae/bench_vqvae" ]; then
  if [ "$(elapsed)" -lt $((budget - 60)) ]; then
    vq_cpp() {
      run_cpp "$bdir/bench/vqvae/bench_vqvae" --device "$device" --threads "$(nproc)" --python /bin/true \
        "${vq[@]}" | tee "$work/vqvae_cpp.txt"
    }
    phase vqvae-cpp optional vq_cpp
    phase vqvae-pytorch optional "$PY" bench/gpu/hf_reference.py vqvae "$work/vqvae_py.json" --device "$device" \
      --threads "$(nproc)" "${vq[@]}"
  else
    skip vqvae "time budget ($budget s) nearly spent"
  fi
else
  skip vqvae "bench_vqvae not built (tier $tier)"
fi

# --- the whole CLI ----------------------------------------------------------------------
if [[ " ${targets[*]} " == *" motiongpt "* ]]; then
  phase cli-version optional run_cpp "$bdir/bin/motiongpt" --version
fi
