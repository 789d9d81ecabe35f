#!/usr/bin/env bash
# lbdem's CI (.ci/run runs exactly this), cheapest check first; any failure stops it:
#  1. clang-format 14 on every tracked *.hpp/*.cpp (tools/check-format.sh);
#  2. g++ Release, warnings as errors (build/gcc): everything; the fast suite;
#  3. clang++ -fsyntax-only, warnings as errors, on every unit step 4 does not build (the coupled
#     drivers, benchmarks, validations: tools/clang-syntax.sh over build/clang-syntax, configured
#     only): instrumented code generation took 1-3 min a file there, and step 4 runs none of them;
#  4. clang++ with AddressSanitizer and UndefinedBehaviorSanitizer at -O1 with line tables
#     (-gline-tables-only: the file and line of every frame of a report), warnings as errors
#     (build/clang): the unit tests, the DEM drivers and lbdem-cg that they run, and the reader
#     fuzz harnesses; clang-tidy on the harnesses (tools/tidy.sh); the fast suite under the
#     sanitizers, which includes a 10 s fuzz run per reader (ctest label fuzz), without the
#     driver simulations (label driver_run) and the fifteen unit tests that take 30-100 s each
#     under ASan (long physics runs whose code the shorter tests cover; g++ runs them all), and
#     without the thread-count tests (solver_thread_tests, not built there: they compare runs
#     bit for bit, which the sanitizers do not check).
# The fast suite is `ctest -LE validation`; run the long validations with
#   ctest --test-dir build/gcc -L validation --output-on-failure
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/deps.sh
bash tools/check-format.sh
jobs=$(nproc)
common=(-G Ninja -DLBDEM_WERROR=ON -DLBDEM_BUILD_BENCHMARKS=ON -DLBDEM_BUILD_EXAMPLES=ON)

cmake -S . -B build/gcc "${common[@]}" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=g++
cmake --build build/gcc -j "$jobs"
ctest --test-dir build/gcc -LE validation -j "$jobs" --output-on-failure --timeout 600

cmake -S . -B build/clang -G Ninja -DLBDEM_WERROR=ON -DCMAKE_CXX_COMPILER=clang++ \
      -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only" \
      -DLBDEM_SANITIZE=address,undefined -DLBDEM_BUILD_FUZZERS=ON -DLBDEM_FUZZ_SECONDS=10 \
      -DCMAKE_EXPORT_COMPILE_COMMANDS=ON -DLBDEM_BUILD_BENCHMARKS=OFF -DLBDEM_BUILD_VALIDATION=OFF \
      -DLBDEM_BUILD_EXAMPLES=ON "-DLBDEM_SKIP_EXAMPLES=cavity;collapse;drag_array;hello_coupled;settling_sphere"
cmake -S . -B build/clang-syntax "${common[@]}" -DCMAKE_CXX_COMPILER=clang++ \
      -DCMAKE_EXPORT_COMPILE_COMMANDS=ON
bash tools/clang-syntax.sh build/clang-syntax build/clang
cmake --build build/clang -j "$jobs"
bash tools/tidy.sh build/clang
# Every sanitizer finding ends the process with an error (-fno-sanitize-recover=all); leaks too.
export ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1
export UBSAN_OPTIONS=print_stacktrace=1
long_under_asan="Solver.VirtualMassStabilisesALightSphereAndKeepsTheDrag|PaperCoupling.PaperModelBounds"
long_under_asan+="|DemStatics.PackingDenseVersusLoose|CgRecorder.DryColumnCollapseRecordedAndStudied"
long_under_asan+="|Solver.BedAtRestStaysAtRest$|PoiseuillePressure.MRTSecondOrder"
long_under_asan+="|DemStatics.SettledPileFloorForceEqualsWeight|DemPile.SlabStressEquals"
long_under_asan+="|CavityCI.TRTAndMRTMatchGhiaRe100TwoGrid|Solver.BedAtRestStaysAtRestBounceBack"
long_under_asan+="|Solver.VirtualMassLightSphereComesToRestAgainstTheCeiling"
long_under_asan+="|Solver.HydrostaticBuoyancyInBothMode|PoiseuillePressure.(BGKSecondOrderBothPatterns|TRTSecondOrder)"
long_under_asan+="|TaylorGreen3D.ViscosityWithinOnePercentD3Q19AndD3Q27"
ctest --test-dir build/clang -LE "validation|driver_run" -E "$long_under_asan" -j "$jobs" \
      --output-on-failure --timeout 600
