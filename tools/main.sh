#!/usr/bin/env bash
# Builds the examples and runs the main job at its defaults: the submerged granular column
# collapse and its rheology study. examples/collapse (a 3 cm column, A = 1.33, 2D, the paper's
# LBM-DEM coupling, 0.5 s of flow) coarse-grains the grains every 0.01 s on the paper's RVE grid
# and probes C1-C7 into out/collapse/cg; `lbdem-cg study` fits mu(G) and phi(G) on the fast-flow
# data and splits each RVE's record into stages (out/collapse/cg/study/study.json); the figure
# script draws the paper's figures into out/collapse/cg/study/figures. About a minute on two
# cores after the build. Extra flags go to the collapse (e.g. --help, --dim 3, --length 0.09
# --tank-length 0.38 for the paper's column).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/deps.sh python3-numpy python3-matplotlib
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DLBDEM_BUILD_TESTS=OFF \
      -DLBDEM_BUILD_BENCHMARKS=OFF -DLBDEM_BUILD_EXAMPLES=ON
cmake --build build/release -j "$(nproc)" --target collapse lbdem-cg
./build/release/examples/collapse/collapse --out out/collapse "$@"
./build/release/examples/lbdem-cg/lbdem-cg study out/collapse/cg
/usr/bin/python3 scripts/cg/study_figures.py out/collapse/cg
echo "figures: out/collapse/cg/study/figures; fitted values beside the paper's: out/collapse/cg/study/study.json"
