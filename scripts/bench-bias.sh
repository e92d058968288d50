#!/bin/sh
# Bench command of the in-flight bias correction (issue 6, acceptance 5): simulates a 20-minute
# orbit (200 Hz output, paper 000's biases injected) and times `probecal flight correct` on the
# automatic segment for each method, without and with the spread over 3 disjoint parts. The time
# is the correction's own (`elapsed_s` of --json: segment choice, the problem's set-up, every
# stage, the covariance and the orbit peak; not reading and aligning the files), best of three,
# with the objective evaluations. Needs a Release build in ./build.
# Usage: scripts/bench-bias.sh [MINUTES]   (default: 20)
set -eu
cd "$(dirname "$0")/.."
exe=./build/app/probecal
[ -x "$exe" ] || { echo "bench-bias: build first (./build/app/probecal)" >&2; exit 2; }
minutes=${1:-20}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$exe" simulate-flight --scenario resources/flights/orbit-laminar.json --biases paper000 \
  --duration $((minutes * 60)) -o "$work/f" > /dev/null
printf '%-8s %-7s %-10s %-12s %-10s %s\n' method spread segment_s elapsed_s evaluations dt_s
for method in staged joint paper; do
  for spread in 0 3; do
    best=""
    for _ in 1 2 3; do
      "$exe" flight correct --config "$work/f/flight.json" --method $method --spread $spread \
        --json > "$work/out.json"
      t=$(sed -n 's/^  "elapsed_s": \([0-9.e-]*\),*/\1/p' "$work/out.json")
      if [ -z "$best" ] || awk -v a="$t" -v b="$best" 'BEGIN { exit !(a < b) }'; then
        best=$t
        n=$(sed -n 's/^  "iterations": \([0-9]*\),*/\1/p' "$work/out.json")
        dt=$(sed -n 's/^  "delta_t_s": \([0-9.e-]*\),*/\1/p' "$work/out.json")
        seg=$(awk -F': ' '/^    "t0_s"/ { a = $2 + 0 } /^    "t1_s"/ { b = $2 + 0 }
          END { printf "%.0f", b - a }' "$work/out.json")
      fi
    done
    printf '%-8s %-7s %-10s %-12s %-10s %s\n' $method $spread "$seg" "$best" "$n" "$dt"
  done
done
