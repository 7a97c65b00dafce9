#!/usr/bin/env bash
# The paper's corridor (scenarios/corridor_single.yaml: a person walking toward the robot in a
# 2.2 m corridor) as two processes over DDS on loopback, the node on the robot's own sensors:
# `stepaside sim --dds` publishes Livox CustomMsg frames and the IMU (no odometry, no people),
# `stepaside node` runs perception: full on them. Passes when the robot yields to the person
# (an AVOIDING transition), reaches its goal and collides with nothing.
# usage: dds_closed_loop_full.sh STEPASIDE_BINARY SOURCE_DIR OUT_DIR
set -euo pipefail
bin=$1 src=$2 out=$3
rm -rf "$out" && mkdir -p "$out"
# A domain of its own per run, so parallel tests and other DDS users on the host do not mix in.
source "$src/tests/ros2/test_domain.sh"

"$bin" node --config "$src/tests/ros2/node_full_perception.yaml" --domain "$domain" --duration 170 \
  --stats "$out/node_stats.json" > "$out/node.log" 2>&1 &
node_pid=$!
stop_node() { kill -INT "$node_pid" 2>/dev/null || true; wait "$node_pid" 2>/dev/null || true; }
trap stop_node EXIT

# Lockstep: a loaded machine slows the run instead of letting the robot outrun its controller.
# 10 s more than the scenario's 45 s: without an initial pose the node stands through the
# odometry's static period (0.5 s) and then the perception's warm-up (2 s), and with 45 s the
# robot once ended 0.6 m short of its goal.
"$bin" sim "$src/scenarios/corridor_single.yaml" --dds --lockstep --lidar-format livox_custom --stop-at-goal \
  --duration 55 --domain "$domain" --out "$out" 2>&1 | tee "$out/sim.log"
stop_node
trap - EXIT
grep -v "node: goal (" "$out/node.log"

summary="$out/summary.json"
fail() { echo "FAIL: $*"; cat "$summary"; exit 1; }
grep -q '"goal_reached": true' "$summary" || fail "the robot did not reach its goal"
grep -q '"collisions": 0,' "$summary" || fail "the robot collided"
grep -q '"to": "AVOIDING"' "$out/node_stats.json" || fail "the robot never yielded to the person"
echo "PASS: full perception over DDS: yielded, reached the goal without collision"
