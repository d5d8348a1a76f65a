#!/usr/bin/env bash
# Installs what the build, the tests and the demo need on Debian 12, only if missing.
# Idempotent; run as root (or with sudo available).
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libtorch-dev libopenblas0-pthread
  libopenmpi-dev openmpi-bin
  libhdf5-dev hdf5-tools
  libssl-dev
  libspdlog-dev libyaml-cpp-dev
  libsentencepiece-dev
  libgtest-dev
  zlib1g-dev libzip-dev
  python3 python3-numpy python3-h5py python3-torch python3-scipy python3-pil python3-nltk
  chromium                 # report.html is tested in a real browser, headless
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}"
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# libtorch links libblas.so.3; make OpenBLAS (pthread) the active one, not the reference
# BLAS, which is much slower for matrix products (figure: bench/README.md).
openblas=/usr/lib/x86_64-linux-gnu/openblas-pthread/libblas.so.3
if [ -e "$openblas" ] && command -v update-alternatives >/dev/null; then
  current=$(update-alternatives --query libblas.so.3-x86_64-linux-gnu 2>/dev/null | awk '/^Value:/{print $2}')
  if [ "$current" != "$openblas" ]; then
    $SUDO update-alternatives --set libblas.so.3-x86_64-linux-gnu "$openblas"
  fi
  openlapack=/usr/lib/x86_64-linux-gnu/openblas-pthread/liblapack.so.3
  if [ -e "$openlapack" ]; then
    $SUDO update-alternatives --set liblapack.so.3-x86_64-linux-gnu "$openlapack" >/dev/null 2>&1 || true
  fi
fi
