#!/usr/bin/env bash
# Installs the dependencies, builds, and runs the whole test suite (unit + verification).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
cd build
ctest --output-on-failure --timeout 900 -j 1
