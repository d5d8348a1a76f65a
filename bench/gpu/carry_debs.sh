#!/usr/bin/env bash
# bench/gpu/carry_debs.sh — run HERE (Debian 12, apt reaching its mirror), once before a
# GPU run: downloads into <repo>/.gpu/debs/ the Debian 12 packages that
# bench/gpu/run_gpu_checks.sh unpacks (dpkg -x, into a prefix under /tmp) on the GPU
# machine, which has PyTorch's libtorch, a compiler, CMake and ninja but none of the
# project's C++ libraries and no network. `.gpu` then travels in the run tool's `carry`.
#
# Two sets (both are downloaded; the run script picks what it builds):
#   check  what the check build needs (-DMOTIONGPT_GPU_CHECK_ONLY=ON: core, safetensors,
#          npy, runtime, llama, gpu_check): spdlog + fmt, OpenSSL's libcrypto, libzip,
#          zlib, and pkgconf (pkg-config finds libzip; the GPU machine may have none)
#   full   the rest of the default configure, for bench_vqvae and the CLI: OpenMPI,
#          HDF5, yaml-cpp, SentencePiece
# Each -dev package is listed with the runtime package its .so link points into; the
# Depends of runtime packages are followed recursively, except the libraries any
# Ubuntu 24.04 / Debian 12 with Python surely has under the same soname (ASSUMED below;
# not libunistring2, say: Ubuntu 24.04 has libunistring.so.5). run_gpu_checks.sh checks
# the built programs' libraries against exactly this split.
set -euo pipefail

root=$(git -C "$(dirname "${BASH_SOURCE[0]}")" rev-parse --show-toplevel)
dest=$root/.gpu/debs

check_pkgs=(libspdlog-dev libspdlog1.10 libfmt-dev libfmt9 libssl-dev libssl3 libzip-dev libzip4
            zlib1g-dev zlib1g pkgconf pkgconf-bin libpkgconf3)
full_pkgs=(libopenmpi-dev libopenmpi3 libhdf5-dev libhdf5-103-1 libyaml-cpp-dev libyaml-cpp0.7
           libsentencepiece-dev libsentencepiece0)
# Not carried: glibc, the GCC runtime, compression libraries every base system has, and
# packages whose libraries nothing here loads (hwloc's dlopened plugins pull X11 and ICU).
ASSUMED=" libc6 libc6-dev libgcc-s1 libstdc++6 gcc-12-base libzstd1 liblzma5 libbz2-1.0 libcrypt1
 libselinux1 libpcre2-8-0 debconf dpkg perl-base libtinfo6 libidn2-0 libgmp10 libffi8
 libsystemd0 libudev1 libcap2 libgcrypt20 libgpg-error0 liblz4-1 libuuid1
 libblkid1 libmount1 libaudit1 libaudit-common libcap-ng0 adduser libhwloc-plugins "

# Recursive Depends (and Pre-Depends) of the runtime packages; -dev packages are taken as
# listed (their own Depends name headers and tools the build does not use).
ASSUMED=" $(echo $ASSUMED) "  # one line, one space between names
declare -A seen=()
queue=("${check_pkgs[@]}" "${full_pkgs[@]}")
while [ ${#queue[@]} -gt 0 ]; do
  p=${queue[0]}
  queue=("${queue[@]:1}")
  [ -n "${seen[$p]:-}" ] && continue
  case "$ASSUMED" in *" $p "*) continue ;; esac
  seen[$p]=1
  case $p in *-dev) continue ;; esac
  while read -r d; do
    [ -n "$d" ] && queue+=("$d")
  done < <(apt-cache depends --no-recommends --no-suggests --no-conflicts --no-breaks --no-replaces \
             --no-enhances "$p" | awk '/^ *(Pre)?Depends:/ && $2 !~ /^</ {print $2}')
done
mapfile -t pkgs < <(printf '%s\n' "${!seen[@]}" | sort)

mkdir -p "$dest"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
chown _apt "$tmp" 2>/dev/null || true  # apt downloads as _apt where it can
(cd "$tmp" && apt-get download -q "${pkgs[@]}" >/dev/null)
rm -f "$dest"/*.deb
mv "$tmp"/*.deb "$dest"/
printf '%s\n' "${pkgs[@]}" >"$dest/PACKAGES"

exclude=$(git -C "$root" rev-parse --git-path info/exclude)
case $exclude in /*) ;; *) exclude=$root/$exclude ;; esac
mkdir -p "$(dirname "$exclude")"
grep -qxF '/.gpu/' "$exclude" 2>/dev/null || echo '/.gpu/' >>"$exclude"

bytes=$(du -cb "$dest"/*.deb | tail -1 | cut -f1)
echo "carry_debs: ${#pkgs[@]} packages in $dest:"
(cd "$dest" && ls -1 *.deb | sed 's/^/  /')
awk -v b="$bytes" 'BEGIN { printf "carry_debs: %.1f MiB in all (the run tool carries at most 64 MiB with the working tree)\n", b / 1048576 }'
if [ "$bytes" -gt $((48 << 20)) ]; then
  echo "carry_debs: more than 48 MiB: too close to the 64 MiB a run may carry" >&2
  exit 1
fi
