#!/usr/bin/env bash
# The main job on the bundled sample: the dam-layout matrix G0..G7 (every subset of three
# candidate check dams, with the platform and the basin) on the demo torrent
# (data-samples/torrent/SOURCE.md) at dp = 1 m: 4 particles through the release, the flow at
# the sections 2.8-5 particles deep. Every group runs until its debris is at rest (the samples'
# stop_at_rest; END caps the simulated time, 300 s), 30-42 s of flow.
# It ends with the path of the matrix report. A finer run: DP=0.7 bash scripts/demo.sh
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
DP="${DP:-1.0}"
END="${END:-300.0}"
JOBS="${JOBS:-2}"
out="out/demo_G0-G7_dp${DP}"
./build/app/debrisflow matrix data-samples/torrent/dams_G0-G7.toml --out "$out" --jobs "$JOBS" \
  --set "numerics.dp=$DP" --set "output.end_time=$END" --set output.interval=10.0
echo "comparison: $out/comparison.csv"
echo "report: $out/report/matrix.html"
