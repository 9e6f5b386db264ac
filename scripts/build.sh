#!/usr/bin/env bash
# Configures and builds debrisflow (Release) in build/ (log: build.log).
#   bash scripts/build.sh [DIR [ARCH_FLAGS [TARGET...]]]   e.g. build-v2 -march=x86-64-v2 test_passes
# DIR defaults to build/, ARCH_FLAGS (also when given as "") to the building machine's x86-64
# level (CMakeLists.txt).
set -euo pipefail
cd "$(dirname "$0")/.."
dir="${1:-build}"
arch=()
[ $# -ge 2 ] && [ -n "$2" ] && arch=("-DDEBRISFLOW_ARCH_FLAGS=$2")   # "" keeps the default (the host's level)
targets=()
[ $# -ge 3 ] && targets=(--target "${@:3}")
log="$dir.log"
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=ON "${arch[@]}" > "$log" 2>&1 || { cat "$log"; exit 1; }
cmake --build "$dir" -j "$(nproc)" "${targets[@]}" >> "$log" 2>&1 || { tail -50 "$log"; exit 1; }
echo "built $dir${targets:+ (${*:3})}"
