#!/usr/bin/env bash
# Builds lbdem's tests with g++ and clang++ (warnings are errors) and runs the fast suite.
# Long validations are excluded here; run them with: ctest --test-dir build/gcc -L validation
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/deps.sh
jobs=$(nproc)
for cc in gcc clang; do
  if [ $cc = gcc ]; then cxx=g++; skip=""; else cxx=clang++; skip="drag_array;settling_sphere"; fi
  # clang++ skips the two drivers that instantiate every coupling variant (17-19 min each at
  # -O3 on two cores, which would take CI past its 30 min); g++ builds and tests them.
  cmake -S . -B build/$cc -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=$cxx \
        -DLBDEM_WERROR=ON -DLBDEM_BUILD_BENCHMARKS=ON -DLBDEM_BUILD_EXAMPLES=ON \
        "-DLBDEM_SKIP_EXAMPLES=$skip"
  cmake --build build/$cc -j "$jobs"
done
# Tests run once (g++ build); the clang++ build proves the code compiles warning-free there too.
ctest --test-dir build/gcc -LE validation -j "$jobs" --output-on-failure --timeout 600
