#!/usr/bin/env bash
# Installs what is missing, builds everything and runs the test suite (labels unit, case,
# gpu; the gpu tests skip themselves without a CUDA device).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install_dependencies.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
cd build
# Tests run side by side, each with OpenMP's threads: threads that spin while they wait take the
# cores the other tests need (two tests of 2 threads on 2 cores took 6.7 times as long as one
# alone, where 2 would be fair). Passive waiting leaves them to the others.
export OMP_WAIT_POLICY=passive
ctest -L "unit|case|gpu" --output-on-failure -j"$(nproc)"
