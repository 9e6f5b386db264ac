#!/usr/bin/env bash
# The unit tests (ctest -L unit: core's unit-core and the module unit tests) built with
# AddressSanitizer and UndefinedBehaviorSanitizer (build-asan/, Debug with -O1), run on the
# installed packages (scripts/install-deps.sh). Any report fails the run
# (halt_on_error, -fno-sanitize-recover). docs/reliability.md records the last result.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
# vptr is left out: CGAL's Arrangement_2 iterators (CGAL/Arrangement_2/Arrangement_2_iterators.h:458) downcast
# a base node to its Face type, which the vptr check reports in every structure test (CGAL's code)
flags="-fsanitize=address,undefined -fno-sanitize=vptr -fno-sanitize-recover=all -fno-omit-frame-pointer -O1 -g"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DBUILD_TESTING=ON -DCMAKE_CXX_FLAGS="$flags" -DDEBRISFLOW_TEST_TIMEOUT=3600 \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" > build-asan.log 2>&1 || { cat build-asan.log; exit 1; }
targets=(test_kernels test_neighbour_search test_rheology test_particle_arrays test_passes test_hydrostatic_start
         test_terrain test_structures test_case_file test_run_watch test_terrain_case test_outputs)
cmake --build build-asan -j "$(nproc)" --target "${targets[@]}" >> build-asan.log 2>&1 || { tail -50 build-asan.log; exit 1; }
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1" UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp"  # third-party caches kept until exit (fontconfig)
cd build-asan && ctest --output-on-failure -j 1 -L unit
