#!/bin/sh
# Bench command of `probecal flight process` (issue 5, acceptance 4): simulates flights of 5, 10
# and 20 minutes (1 kHz probe DAQ, 200 Hz INS, 50/10/5 Hz autopilot, 1 Hz PTU, laminar orbit with
# airspeed changes) and times the processing of each, with its peak memory (GNU time), so that
# time and memory can be read against the flight length. Needs a Release build in ./build.
# Usage: scripts/bench-flight.sh [MINUTES...]   (default: 5 10 20)
set -eu
cd "$(dirname "$0")/.."
exe=./build/app/probecal
[ -x "$exe" ] || { echo "bench-flight: build first (./build/app/probecal)" >&2; exit 2; }
[ -x /usr/bin/time ] || { echo "bench-flight: needs GNU time (apt-get install time)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
minutes=${*:-5 10 20}
printf '%-8s %-10s %-12s %-12s %s\n' minutes samples wall_s cpu_s max_rss_MiB
for m in $minutes; do
  d="$work/f$m"
  "$exe" simulate-flight --scenario resources/flights/orbit-laminar.json --biases none \
    --duration $((m * 60)) -o "$d" > /dev/null
  # Best of three runs (page cache warm after the first).
  best=""
  for _ in 1 2 3; do
    /usr/bin/time -f '%e %U %S %M' -o "$d/time.txt" "$exe" flight process --config "$d/flight.json" \
      -o "$d/wind.nc" > /dev/null
    read -r wall user sys rss < "$d/time.txt"
    if [ -z "$best" ] || awk -v a="$wall" -v b="$best" 'BEGIN { exit !(a < b) }'; then
      best=$wall; cpu=$(awk -v u="$user" -v s="$sys" 'BEGIN { print u + s }'); mem=$((rss / 1024))
    fi
  done
  samples=$("$exe" flight process --config "$d/flight.json" -o "$d/wind.nc" --json |
    sed -n 's/^  "samples": \([0-9]*\),*/\1/p')
  printf '%-8s %-10s %-12s %-12s %s\n' "$m" "$samples" "$best" "$cpu" "$mem"
  rm -rf "$d"
done
