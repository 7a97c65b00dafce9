#!/usr/bin/env bash
# Runs short scenarios with the CLI, opens each report.html in headless Chromium and fails on a
# JavaScript error, a blank canvas or a layer that drew nothing (the page's #selftest hook
# reports all three; `#selftest=a,b` also requires layers a and b to have something to show).
#   - the demo (passive controller): the replay without pipeline layers;
#   - stationary_single with the proactive pipeline: a person walks at the standing robot, so
#     the tracks, the potential field, the candidates, x* and the band must all be drawn;
#   - the same in full perception (LiDAR and IMU only): the points the pipeline's free-space
#     test marked dynamic must be drawn too.
# usage: report_in_chromium.sh STEPASIDE_BINARY SOURCE_DIR WORK_DIR
set -euo pipefail
bin=$1 src=$2 work=$3
browser=$(command -v chromium || command -v chromium-browser || true)
if [[ -z "$browser" ]]; then
  echo "chromium is not installed: run scripts/setup --tests" >&2
  exit 1
fi
rm -rf "$work" && mkdir -p "$work"

# check NAME SCENARIO SELFTEST_HASH [sim options...]
check() {
  local name=$1 scenario=$2 hash=$3
  shift 3
  "$bin" sim "$src/scenarios/$scenario" --out "$work/$name" --no-mcap --quiet "$@" >"$work/$name.log"
  local report="$work/$name/report.html"
  [[ -s "$report" ]] || { echo "$name: no report written" >&2; return 1; }
  # No network, a throwaway profile, and the flags that keep Chromium from phoning home.
  local dom
  dom=$("$browser" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --user-data-dir="$work/profile-$name" --virtual-time-budget=5000 --dump-dom "file://$report$hash" \
    2>"$work/chromium-$name.log")
  local result
  result=$(grep -o 'SELFTEST [A-Z]* [^<]*' <<<"$dom" || true)
  echo "$name: ${result:-no self-test result (the page script did not run to the end)}"
  [[ "$result" == "SELFTEST PASS"* ]]
}

check demo demo.yaml "#selftest" --duration 6
check proactive stationary_single.yaml "#selftest=lidar,tracks,ellipses,field,candidates,avoidance,band" \
  --controller proactive --duration 8
check proactive-full stationary_single.yaml "#selftest=lidar,dynamic,tracks,avoidance" \
  --controller proactive --perception full --duration 8
