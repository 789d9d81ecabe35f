#!/usr/bin/env bash
# Builds the examples and runs the main job at its defaults: the submerged granular column
# collapse (examples/collapse: a 3 cm column, A = 1.33, 2D, LBM-DEM with PSM coupling, 0.5 s of
# flow; a few minutes on two cores). Output goes to out/collapse; extra flags are passed on
# (e.g. --help, --dim 3, --length 0.09 --tank-length 0.38 for the paper's column).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/deps.sh
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DLBDEM_BUILD_TESTS=OFF \
      -DLBDEM_BUILD_BENCHMARKS=OFF -DLBDEM_BUILD_EXAMPLES=ON
cmake --build build/release -j "$(nproc)" --target collapse
./build/release/examples/collapse/collapse --out out/collapse "$@"
