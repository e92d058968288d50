#!/bin/sh
# The main job: install what is missing, build, then fit a bundled real Aeroprobe calibration
# file, print its validation table, apply the calibration to the file's validation points, and
# drive the simulated rig (VXM traverse + DSA3217 scanner, virtual time) through a bench check.
set -eu
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build --target probecal
mkdir -p build/demo
PCF=tests/data/calibration/aeroprobe-nasa-16328/16328-1/16328-1_M100.csv
echo "== probecal fit: probe 16328-1 at Mach 0.10 (490 calibration points, 95 validation points)"
./build/app/probecal fit --pcf "$PCF" -o build/demo/16328-1.cal.json
echo "== probecal apply: the calibration applied to the 95 validation points"
./build/app/probecal pcf-export --pcf "$PCF" -o build/demo/16328-1-validation.csv
./build/app/probecal apply --calibration build/demo/16328-1.cal.json \
  --input build/demo/16328-1-validation.csv -o build/demo/16328-1-flow.csv
head -4 build/demo/16328-1-flow.csv | cut -c1-160
echo "== probecal rig --simulated: home, move to flow angles alpha 4, beta -2 deg, sample 1 s"
./build/app/probecal rig --config resources/rigs/lab-vxm-dsa3217.json --simulated \
  status home flow 4 -2 sample 1 status
