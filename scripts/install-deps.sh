#!/usr/bin/env bash
# Installs the Debian 12 packages mite builds and tests with. Idempotent; run as root.
# Packages already present are not reinstalled, and the package index is refreshed
# at most once per invocation (only when something is missing).
set -euo pipefail

packages=(
  build-essential cmake make pkg-config git ca-certificates
  libeigen3-dev         # autonomy/nn, sim
  libode-dev            # sim/ physics (double precision build)
  libopencv-dev         # navigate/ FAST, KLT, essential matrix; render/ PNG I/O (CMake config ships only here)
  libosmesa6-dev        # render/ offscreen OpenGL
  nlohmann-json3-dev    # scenarios/ JSON
  libcli11-dev          # the mite CLI
  libgtest-dev libgmock-dev
  libbenchmark-dev      # bench/
  dataset-fashion-mnist # classification data (IDX files)
  clang libclang-rt-14-dev # tests/fuzz libFuzzer builds (docs/RELIABILITY.md); g++ builds everything else
  chromium              # tests/sweep: report.html and summary.html opened headless
  libopenmpi-dev openmpi-bin # mite sweep across MPI ranks (MITE_WITH_MPI)
  pybind11-dev python3-dev # python/: the mite Python module (docs/PYTHON.md)
  python3-numpy python3-pytest # its frames as arrays; its tests under ctest
  python3-matplotlib python3-pil # python/examples (plots, contact sheets); PNGs read back in its tests
  python3-torch         # python/examples/torch_policy.py (~180 MB with libtorch)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: missing packages: ${missing[*]}" >&2
  echo "install-deps: run as root (sudo $0) to install them" >&2
  exit 1
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update
apt-get install -y --no-install-recommends "${missing[@]}"
