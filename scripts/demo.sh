#!/usr/bin/env bash
# The main job on the bundled sample: the dam-layout matrix G0..G7 (every subset of three
# candidate check dams, with the platform and the basin) on the demo torrent
# (data-samples/torrent/SOURCE.md) at dp = 0.65 m: 6 particles through the release, the flow at
# the sections at least 4 particles deep, under the leapfrog integrator. Every group runs until
# its debris is at rest (the samples' stop_at_rest; END caps the simulated time, 300 s), 29-45 s
# of flow; about 11 min on 2 cores once built. It ends with the path of the matrix report.
# A coarser, quicker run: DP=1.0 bash scripts/demo.sh
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
DP="${DP:-0.65}"
END="${END:-300.0}"
JOBS="${JOBS:-2}"
out="out/demo_G0-G7_dp${DP}"
./build/app/debrisflow matrix data-samples/torrent/dams_G0-G7.toml --out "$out" --jobs "$JOBS" \
  --set "numerics.dp=$DP" --set "output.end_time=$END" --set output.interval=10.0
echo "comparison: $out/comparison.csv"
echo "report: $out/report/matrix.html"
