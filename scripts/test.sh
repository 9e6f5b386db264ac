#!/usr/bin/env bash
# Installs the dependencies, builds, and runs the whole test suite (unit + verification), then
# the core unit tests again in a build for x86-64-v2 (4 SIMD lanes), so the pair loops are tested
# at a second SIMD width besides the building machine's (8 or 16 lanes on most machines).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
(cd build && ctest --output-on-failure --timeout 900 -j 1 -LE validation)
bash scripts/build.sh build-v2 -march=x86-64-v2 test_kernels test_neighbour_search test_rheology test_particle_arrays test_passes test_hydrostatic_start
(cd build-v2 && ctest --output-on-failure --timeout 900 -j 1 -L core)
