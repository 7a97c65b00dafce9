#!/usr/bin/env bash
# The DDS closed loop (dds_closed_loop.sh) with the simulator starved of CPU, as a heavily loaded
# machine starves it, without loading the host: the simulator is stopped STOP_S of every
# STOP_S + RUN_S seconds (SIGSTOP/SIGCONT), so its periods take more wall time than the
# Pipeline's sensor_timeout. A manual check of the node's staleness judgement (docs/ros2.md),
# not in CTest (it takes about 25 s of wall time). Passes when the robot reaches its goal
# without a collision; prints the stops the node logged.
#   dds_closed_loop_starved.sh STEPASIDE_BINARY SOURCE_DIR OUT_DIR [STOP_S [RUN_S]]
set -euo pipefail
bin=$1 src=$2 out=$3 stop_s=${4:-0.3} run_s=${5:-0.02}
rm -rf "$out" && mkdir -p "$out"
# A domain of its own per run, so parallel tests and other DDS users on the host do not mix in.
source "$src/tests/ros2/test_domain.sh"
"$bin" node --config "$src/tests/ros2/node_truth_odometry.yaml" --domain "$domain" --duration 200 \
  --stats "$out/node_stats.json" > "$out/node.log" 2>&1 &
node_pid=$!
"$bin" sim "$src/tests/ros2/corridor_dds.yaml" --dds --lockstep --publish-odometry --stop-at-goal --domain "$domain" \
  --out "$out" > "$out/sim.log" 2>&1 &
sim_pid=$!
cleanup() { kill -CONT "$sim_pid" 2>/dev/null || true; kill -INT "$node_pid" 2>/dev/null || true; wait 2>/dev/null || true; }
trap cleanup EXIT
while kill -0 "$sim_pid" 2>/dev/null; do
  kill -STOP "$sim_pid" 2>/dev/null || break
  sleep "$stop_s"
  kill -CONT "$sim_pid" 2>/dev/null || break
  sleep "$run_s"
done
wait "$sim_pid" || true
cleanup
trap - EXIT
summary="$out/summary.json"
echo "stops logged by the node: $(grep -c 'stopping' "$out/node.log" || true)"
grep 'stopping' "$out/node.log" | head -5 || true
grep -E '"(goal_reached|time_to_goal_s|final_goal_distance_m|wall_time_s|periods|collisions)"' "$summary"
grep -q '"goal_reached": true' "$summary" || { echo "FAIL: the robot did not reach its goal"; exit 1; }
grep -q '"collisions": 0,' "$summary" || { echo "FAIL: the robot collided"; exit 1; }
echo "PASS: goal reached without collision with the simulator starved"
