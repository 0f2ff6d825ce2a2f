#!/usr/bin/env bash
# Installs what is missing, builds everything and runs the test suite (labels unit, case,
# gpu; the gpu tests skip themselves without a CUDA device).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install_dependencies.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
cd build
ctest -L "unit|case|gpu" --output-on-failure -j"$(nproc)"
