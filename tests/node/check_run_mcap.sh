#!/usr/bin/env bash
# Runs a short scenario with the CLI and checks its run.mcap with validate_mcap.mjs (the
# reference npm implementations: indexed read, CRCs, CDR decoding, Foxglove JSON schemas).
# usage: check_run_mcap.sh STEPASIDE_BINARY SOURCE_DIR WORK_DIR
set -euo pipefail
bin=$1 src=$2 work=$3
here="$src/tests/node"
command -v node >/dev/null || { echo "node is not installed: run scripts/setup --tests" >&2; exit 1; }
[[ -d "$here/node_modules/@mcap/core" ]] || { echo "tests/node has no node_modules: run scripts/setup --tests" >&2; exit 1; }
rm -rf "$work" && mkdir -p "$work"
"$bin" sim "$src/scenarios/demo.yaml" --duration 4 --no-counterfactual --out "$work/run" --quiet >"$work/sim.log"
[[ -s "$work/run/run.mcap" ]] || { echo "no run.mcap written" >&2; exit 1; }
node "$here/validate_mcap.mjs" "$work/run/run.mcap" \
  --topics /livox/lidar,/livox/imu,/ground_truth/odom,/tf,/people,/lidar/points,/map
