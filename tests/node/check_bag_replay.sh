#!/usr/bin/env bash
# A ROS 2 bag written by the npm libraries replays to the same perception as the in-process run
# (issue 8). The corridor with full perception (LiDAR and IMU only) runs in closed loop in one
# process; write_bag.mjs turns its sensor inputs into a Livox-style bag (CustomMsg, Imu in g,
# absolute stamps) with @mcap/core and @foxglove/rosmsg2-serialization; `stepaside replay` runs
# the Pipeline on that bag from the same start; compare_replay.mjs then requires the same
# confirmed tracks at the same places, cycle for cycle.
# usage: check_bag_replay.sh STEPASIDE_BINARY SOURCE_DIR WORK_DIR   (exit 77: skipped, no Node.js)
set -euo pipefail
bin=$1 src=$2 work=$3
here="$src/tests/node"
command -v node >/dev/null || { echo "SKIP: node is not installed (scripts/setup --tests installs it)"; exit 77; }
[[ -d "$here/node_modules/@mcap/core" && -d "$here/node_modules/@foxglove/wasm-zstd" ]] ||
  { echo "SKIP: tests/node has no node_modules (scripts/setup --tests runs npm ci there)"; exit 77; }
rm -rf "$work" && mkdir -p "$work"
# 14 s: the walker comes into view and is tracked for about 4.5 s.
"$bin" sim "$src/scenarios/corridor_single.yaml" --controller proactive --perception full --duration 14 \
  --no-counterfactual --out "$work/sim" --quiet >"$work/sim.log"
node "$here/write_bag.mjs" "$work/sim/run.mcap" "$work/bag.mcap"
# The scenario's start pose at the standing trunk height (what the in-process run starts from)
# and its goal.
"$bin" replay "$work/bag.mcap" --perception full --initial-pose 0 0 0.30 0 --goal 20 0 0 \
  --out "$work/replay" >"$work/replay.log" 2>&1 || { cat "$work/replay.log" >&2; exit 1; }
# The bag carries points as float32 with integer-nanosecond offsets, so the replay's poses differ
# from the in-process run's in the last digits, and a point near a voxel's face can fall on the
# other side. In the first frames of a track (15-20 points at 9-10 m) that one point moves the
# centroid by about 0.01 m and the first velocity by up to 0.04 m/s; afterwards the two agree to
# the report's rounding.
node "$here/compare_replay.mjs" "$work/sim/report.html" "$work/replay/diagnostics.jsonl" --min-track-cycles 20 \
  --tolerance 0.02 --velocity-tolerance 0.05
# The replay's own run.mcap: the bag's messages as they were, /cmd_vel and the Pipeline's topics.
node "$here/validate_mcap.mjs" "$work/replay/run.mcap" \
  --topics /cmd_vel,/stepaside/tracks,/stepaside/avoidance,/stepaside/plan,/stepaside/dynamic_points,/stepaside/state
[[ -s "$work/replay/report.html" ]] || { echo "replay wrote no report.html" >&2; exit 1; }
