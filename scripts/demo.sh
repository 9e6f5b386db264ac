#!/usr/bin/env bash
# The main job on the bundled sample: the dam-layout matrix G0..G7 (every subset of three
# candidate check dams, with the platform and the basin) on the synthetic torrent catchment,
# at a coarse resolution (dp = 2 m, 30 s of flow) that finishes in about 10 minutes on 2 cores.
# It ends with the path of the matrix report. A finer run: DP=1 END=60 bash scripts/demo.sh
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
DP="${DP:-2.0}"
END="${END:-30.0}"
JOBS="${JOBS:-2}"
out="out/demo_G0-G7_dp${DP}"
./build/app/debrisflow matrix data-samples/catchment/dams_G0-G7.toml --out "$out" --jobs "$JOBS" \
  --set "numerics.dp=$DP" --set "output.end_time=$END" --set output.interval=10.0
echo "comparison: $out/comparison.csv"
echo "report: $out/report/matrix.html"
