#!/usr/bin/env bash
# Install irid's build and run dependencies from Debian 12 packages.
# Idempotent: checks first; installs with apt-get when run as root; otherwise
# prints the exact command to run and exits non-zero.
set -euo pipefail

packages=(
  build-essential     # gcc, make
  cmake
  pkg-config
  pocl-opencl-icd     # the CPU OpenCL device
  ocl-icd-opencl-dev  # the ICD loader (libOpenCL)
  opencl-c-headers    # Khronos headers (CL_TARGET_OPENCL_VERSION=120)
  libopenexr-dev      # OpenEXRCore C API (openexr.h)
  libimath-dev
  libjansson-dev      # JSON scene and stack files
  libpng-dev          # PNG previews
  clang               # the spir64 portability check of the kernels; the fuzz build
  libclang-rt-14-dev  # make fuzz, fuzz-replay: libFuzzer, ASan and UBSan runtimes of clang 14
  python3             # scenes/tools/gen_patches.py (the scene patch generator)
  python3-venv        # make bench: a venv for the tmm peer when python3 lacks it
  gnuplot-nox         # make bench: the plots (pngcairo terminal)
  libllvm19           # make bench: the LLVM of Mitsuba 3's Dr.Jit (bench/mitsuba.sh; Debian 12's libLLVM-15 crashes it)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

cmd="apt-get install -y --no-install-recommends ${missing[*]}"
if [ "$(id -u)" -eq 0 ]; then
  echo "install-deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  # shellcheck disable=SC2086
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
  echo "install-deps: done"
else
  echo "install-deps: missing packages: ${missing[*]}" >&2
  echo "install-deps: run as root:  sudo apt-get update && sudo $cmd" >&2
  exit 1
fi
