#!/usr/bin/env bash
# Builds the examples and runs the main job at its defaults: the lid-driven cavity
# (the default collapse driver replaces it once it exists). Output goes to out/cavity.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/deps.sh
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DLBDEM_BUILD_TESTS=OFF \
      -DLBDEM_BUILD_BENCHMARKS=OFF -DLBDEM_BUILD_EXAMPLES=ON
cmake --build build/release -j "$(nproc)" --target cavity
./build/release/examples/cavity/cavity --out out/cavity "$@"
