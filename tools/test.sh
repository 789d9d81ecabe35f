#!/usr/bin/env bash
# Builds lbdem's tests with g++ and clang++ (warnings are errors) and runs the fast suite.
# Long validations are excluded here; run them with: ctest --test-dir build/gcc -L validation
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/deps.sh
jobs=$(nproc)
for cc in gcc clang; do
  if [ $cc = gcc ]; then cxx=g++; else cxx=clang++; fi
  cmake -S . -B build/$cc -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=$cxx \
        -DLBDEM_WERROR=ON -DLBDEM_BUILD_BENCHMARKS=ON -DLBDEM_BUILD_EXAMPLES=ON
  cmake --build build/$cc -j "$jobs"
done
# Tests run once (g++ build); the clang++ build proves the code compiles warning-free there too.
ctest --test-dir build/gcc -LE validation -j "$jobs" --output-on-failure --timeout 600
