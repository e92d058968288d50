#!/bin/sh
# Screenshots of the workstation's panels for docs/images (issue #8): the GUI tour on the
# simulated rig under Xvfb (a real X server, the real xcb platform; not the offscreen one).
# Usage: scripts/screenshots.sh [OUT_DIR]   (default: docs/images). Build first.
set -eu
cd "$(dirname "$0")/.."
exe=./build/app/probecal
[ -x "$exe" ] || { echo "screenshots: build first (./build/app/probecal)" >&2; exit 2; }
command -v xvfb-run > /dev/null || { echo "screenshots: needs xvfb-run (apt-get install xvfb)" >&2; exit 2; }
out=${1:-docs/images}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$exe" simulate-flight --scenario resources/flights/orbit-laminar.json --biases paper000 \
  --duration 600 -o "$tmp/flight" > /dev/null
env -u QT_QPA_PLATFORM xvfb-run -a -s "-screen 0 1400x860x24" \
  "$exe" gui --tour "$out" --db "$tmp/tour.db" --plan resources/plans/demo-coarse.json \
  --flight "$tmp/flight/flight.json"
