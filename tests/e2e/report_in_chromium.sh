#!/usr/bin/env bash
# Runs a short scenario with the CLI, opens its report.html in headless Chromium and fails on a
# JavaScript error or a blank canvas (the page's #selftest hook reports both).
# usage: report_in_chromium.sh STEPASIDE_BINARY SOURCE_DIR WORK_DIR
set -euo pipefail
bin=$1 src=$2 work=$3
browser=$(command -v chromium || command -v chromium-browser || true)
if [[ -z "$browser" ]]; then
  echo "chromium is not installed: run scripts/setup --tests" >&2
  exit 1
fi
rm -rf "$work" && mkdir -p "$work"
"$bin" sim "$src/scenarios/demo.yaml" --duration 6 --out "$work/run" --quiet >"$work/sim.log"
report="$work/run/report.html"
[[ -s "$report" ]] || { echo "no report written" >&2; exit 1; }
# No network, a throwaway profile, and the flags that keep Chromium from phoning home.
dom=$("$browser" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
  --disable-background-networking --disable-component-update --disable-sync \
  --user-data-dir="$work/profile" --virtual-time-budget=5000 --dump-dom "file://$report#selftest" 2>"$work/chromium.log")
result=$(grep -o 'SELFTEST [A-Z]* [^<]*' <<<"$dom" || true)
echo "${result:-no self-test result (the page script did not run to the end)}"
[[ "$result" == "SELFTEST PASS"* ]]
