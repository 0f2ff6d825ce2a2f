#!/usr/bin/env bash
# Installs what is missing, builds, and runs `tumbler run` on the embedded default case.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install_dependencies.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)" --target tumbler
./build/tumbler run "$@"
