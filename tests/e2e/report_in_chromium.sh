#!/usr/bin/env bash
# Runs short scenarios with the CLI, opens each report.html in headless Chromium and fails on a
# JavaScript error, a blank canvas or a layer that drew nothing (the page's #selftest hook
# reports all three; `#selftest=a,b` also requires layers a and b to have something to show).
#   - the demo (passive controller): the replay without pipeline layers;
#   - stationary_single with the proactive pipeline: a person walks at the standing robot, so
#     the tracks, the potential field, the candidates, x* and the band must all be drawn;
#   - the same in full perception (LiDAR and IMU only): the points the pipeline's free-space
#     test marked dynamic must be drawn too;
#   - that run's run.mcap through `stepaside replay`: the same layers without ground truth.
# usage: report_in_chromium.sh STEPASIDE_BINARY SOURCE_DIR WORK_DIR
set -euo pipefail
bin=$1 src=$2 work=$3
browser=$(command -v chromium || command -v chromium-browser || true)
if [[ -z "$browser" ]]; then
  echo "chromium is not installed: run scripts/setup --tests" >&2
  exit 1
fi
rm -rf "$work" && mkdir -p "$work"

# open_report NAME REPORT SELFTEST_HASH: the page's self-test result in headless Chromium.
open_report() {
  local name=$1 report=$2 hash=$3
  [[ -s "$report" ]] || { echo "$name: no report written" >&2; return 1; }
  # No network, a throwaway profile, and the flags that keep Chromium from phoning home.
  local dom
  dom=$("$browser" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --user-data-dir="$work/profile-$name" --virtual-time-budget=5000 --dump-dom "file://$report$hash" \
    2>"$work/chromium-$name.log")
  printf '%s\n' "$dom" >"$work/dom-$name.html"
  local result
  result=$(grep -o 'SELFTEST [A-Z]* [^<]*' <<<"$dom" || true)
  echo "$name: ${result:-no self-test result (the page script did not run to the end)}"
  [[ "$result" == "SELFTEST PASS"* ]]
}

# check NAME SCENARIO SELFTEST_HASH [sim options...]
check() {
  local name=$1 scenario=$2 hash=$3
  shift 3
  "$bin" sim "$src/scenarios/$scenario" --out "$work/$name" --quiet "$@" >"$work/$name.log"
  open_report "$name" "$work/$name/report.html" "$hash"
}

check demo demo.yaml "#selftest" --duration 6 --no-mcap
check proactive stationary_single.yaml "#selftest=lidar,tracks,ellipses,field,candidates,avoidance,band" \
  --controller proactive --duration 8 --no-mcap
# The summary table says how close the robot came to a person and to a wall.
for row in "min. clearance to a person" "min. clearance to a wall"; do
  grep -q "<th>$row</th><td[^>]*>[0-9.-]* m</td>" "$work/dom-proactive.html" ||
    { echo "proactive: the summary has no row '$row' with a distance" >&2; exit 1; }
done
check proactive-full stationary_single.yaml "#selftest=lidar,dynamic,tracks,avoidance" \
  --controller proactive --perception full --duration 8
# The last run's run.mcap replayed as a bag: the report of a run without ground truth shows the
# Pipeline's own points, tracks and avoidance.
"$bin" replay "$work/proactive-full/run.mcap" --perception full --accel-in-g false --out "$work/replay" \
  >"$work/replay.log" 2>&1 || { cat "$work/replay.log" >&2; exit 1; }
open_report replay "$work/replay/report.html" "#selftest=lidar,dynamic,tracks,avoidance"
