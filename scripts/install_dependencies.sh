#!/usr/bin/env bash
# Installs the Debian packages Tumbler builds and runs with (bookworm names).
# Safe to rerun: it asks apt only for what is missing. CUDA is not installed here:
# CMake uses the machine's own toolkit when one is found (nvcc on the PATH or
# /usr/local/cuda), and builds CPU-only otherwise.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libdeal.ii-dev            # deal.II 9.4 (ParameterHandler, HDF5 wrappers, FE)
  libeigen3-dev
  libhdf5-openmpi-dev       # the HDF5 build deal.II links; never the serial one
  openmpi-bin               # mpiexec: the liner test on two ranks, `mpirun -np N tumbler liner`
  libvtk9-dev               # CommonCore, CommonDataModel, IOXML are used
  libcli11-dev libfmt-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  numdiff                   # tests/cases: the expected summaries
  clang-format              # .ci/run checks the tree is formatted (.clang-format)
  liggghts                  # the benchmark runs LIGGGHTS 3.8 beside Tumbler (validation/perf)
  python3-numpy python3-h5py python3-matplotlib
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_dependencies: all packages present"
  exit 0
fi

echo "install_dependencies: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
