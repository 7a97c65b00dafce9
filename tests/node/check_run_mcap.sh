#!/usr/bin/env bash
# Runs a short scenario with the CLI and checks its run.mcap with validate_mcap.mjs (the
# reference npm implementations: indexed read, CRCs, CDR decoding, Foxglove JSON schemas).
# usage: check_run_mcap.sh STEPASIDE_BINARY SOURCE_DIR WORK_DIR
set -euo pipefail
bin=$1 src=$2 work=$3
here="$src/tests/node"
command -v node >/dev/null || { echo "SKIP: node is not installed (scripts/setup --tests installs it)"; exit 77; }
[[ -d "$here/node_modules/@mcap/core" ]] || { echo "SKIP: tests/node has no node_modules (scripts/setup --tests runs npm ci there)"; exit 77; }
rm -rf "$work" && mkdir -p "$work"
# The demo with the proactive Pipeline driving: by 6 s it is avoiding the first walker, so
# every topic of the simulator and of the Pipeline (the potential field too) has messages.
"$bin" sim "$src/scenarios/demo.yaml" --controller proactive --duration 6 --no-counterfactual --out "$work/run" \
  --quiet >"$work/sim.log"
[[ -s "$work/run/run.mcap" ]] || { echo "no run.mcap written" >&2; exit 1; }
node "$here/validate_mcap.mjs" "$work/run/run.mcap" \
  --topics /livox/lidar,/livox/imu,/ground_truth/odom,/tf,/people,/lidar/points,/map,/stepaside/tracks,\
/stepaside/avoidance,/stepaside/plan,/stepaside/potential_field,/stepaside/dynamic_points,/stepaside/state
