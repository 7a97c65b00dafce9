#!/usr/bin/env bash
# Two processes over DDS on loopback, as on a robot: `stepaside sim --dds` publishes the LiDAR,
# IMU and true odometry of a corridor run and takes /cmd_vel; `stepaside node` runs the Pipeline
# on those topics. Passes when the robot reaches its goal without a collision (and the simulator
# wrote its report and run.mcap). The node's own
# time per cycle (DDS, conversions, publishing) is reported, not asserted: a timing limit in a
# test fails at random on a loaded machine (it did: 2.6 ms once in four runs); the 1 ms target
# is read from node_stats.json (`stepaside node --stats`) on a quiet machine.
#   dds_closed_loop.sh STEPASIDE_BINARY SOURCE_DIR OUT_DIR
set -euo pipefail
bin=$1 src=$2 out=$3
rm -rf "$out" && mkdir -p "$out"
# A domain of its own per run, so parallel tests and other DDS users on the host do not mix in.
source "$src/tests/ros2/test_domain.sh"

"$bin" node --config "$src/tests/ros2/node_truth_odometry.yaml" --domain "$domain" --duration 55 \
  --stats "$out/node_stats.json" > "$out/node.log" 2>&1 &
node_pid=$!
stop_node() { kill -INT "$node_pid" 2>/dev/null || true; wait "$node_pid" 2>/dev/null || true; }
trap stop_node EXIT

# Lockstep: the simulator waits for each command, so a loaded CI machine slows the run instead
# of letting the simulated robot outrun its controller.
"$bin" sim "$src/tests/ros2/corridor_dds.yaml" --dds --lockstep --publish-odometry --stop-at-goal --domain "$domain" \
  --out "$out" 2>&1 | tee "$out/sim.log"
stop_node
trap - EXIT
cat "$out/node.log"

summary="$out/summary.json"
fail() { echo "FAIL: $*"; cat "$summary"; exit 1; }
grep -q '"goal_reached": true' "$summary" || fail "the robot did not reach its goal"
grep -q '"collisions": 0,' "$summary" || fail "the robot collided"
grep -q '"commands_received": 0,' "$summary" && fail "the simulator received no /cmd_vel"
[[ -s "$out/report.html" ]] && grep -q '"controller":"dds"' "$out/report.html" || fail "no report.html of the DDS run"
[[ -s "$out/run.mcap" ]] || fail "no run.mcap of the DDS run"
median=$(sed -n 's/.*"overhead_ms_median": \([0-9.e+-]*\).*/\1/p' "$out/node_stats.json")
[[ -n "$median" ]] || fail "no node statistics"
echo "PASS: goal reached without collision over DDS; node overhead median ${median} ms per cycle"
