#!/usr/bin/env bash
# The main job on the bundled sample. For now (engine issue): the 3D dam break against
# Martin & Moyce; the dam-layout matrix on the sample DEM replaces it when the scenario
# matrix lands.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
out=out/demo_dam_break
./build/app/debrisflow run data-samples/verification/dam_break.toml --set numerics.dp=0.01 --out "$out" --threads "$(nproc)"
echo "results: $out (open $out/particles.pvd in ParaView; summary in $out/summary.json)"
