#!/bin/sh
# The main job: install what is missing, build, then run the headless demo on the simulated rig:
# a bench check of the rig, a calibration sweep of probe "Kirk" (coarse grid, adaptive dwell,
# virtual time) into the embedded SQLite probe library, the fit validated on points it never saw
# (stored as Kirk's version 1), its export as JSON and MATLAB .mat for the flight pipeline and
# its PDF report (rendered headless).
# Also fits one bundled real Aeroprobe calibration file and applies it. Then the flight side: a
# real ArduPilot log described, a synthetic flight with a known wind written in the real file
# formats, its probe calibration imported as probe "Spock", and the flight processed with
# Spock's calibration from the library into CF-1.8 NetCDF, judged against the truth.
set -eu
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build --target probecal
P=./build/app/probecal
D=build/demo
rm -rf "$D"
mkdir -p "$D"
DB="$D/probecal.db"
RIG=resources/rigs/lab-vxm-dsa3217.json
echo "== probecal rig --simulated: home, move to flow angles alpha 4, beta -2 deg, sample 1 s"
$P rig --config "$RIG" --simulated status home flow 4 -2 sample 1 status
echo "== probecal sweep: probe Kirk on the simulated rig (virtual time), points into $DB"
$P probe add Kirk --serial SIM-001 --notes "demo probe (simulated Aeroprobe 16328-11)" --db "$DB"
$P sweep --rig "$RIG" --plan resources/plans/demo-coarse.json --probe Kirk --db "$DB" \
  --simulated --seed 1 \
  --sim-probe tests/data/calibration/aeroprobe-nasa-16328/16328-11/16328-11_M150.csv --preview
$P sweep --rig "$RIG" --plan resources/plans/demo-coarse.json --probe Kirk --db "$DB" \
  --simulated --seed 1 \
  --sim-probe tests/data/calibration/aeroprobe-nasa-16328/16328-11/16328-11_M150.csv
echo "== probecal fit --probe Kirk: validated on the sweep's validation points, stored as a version"
$P fit --probe Kirk --db "$DB"
echo "== probecal export: JSON and MATLAB .mat for the flight pipeline"
$P export --probe Kirk --format json -o "$D/Kirk.cal.json" --db "$DB"
$P export --probe Kirk --format mat -o "$D/Kirk.cal.mat" --db "$DB"
$P probe show Kirk --db "$DB"
echo "== probecal report calibration: Kirk's version 1 as a PDF, rendered headless"
$P report calibration --probe Kirk -o "$D/Kirk-calibration.pdf" --png "$D/Kirk-calibration-p1.png" \
  --db "$DB"
PCF=tests/data/calibration/aeroprobe-nasa-16328/16328-1/16328-1_M100.csv
echo "== probecal fit: real probe 16328-1 at Mach 0.10 (490 calibration points, 95 validation points)"
$P fit --pcf "$PCF" -o "$D/16328-1.cal.json"
echo "== probecal apply: the calibration applied to the 95 validation points"
$P pcf-export --pcf "$PCF" -o "$D/16328-1-validation.csv"
$P apply --calibration "$D/16328-1.cal.json" --input "$D/16328-1-validation.csv" \
  -o "$D/16328-1-flow.csv"
head -4 "$D/16328-1-flow.csv" | cut -c1-160
echo "== probecal log info: a real ArduPlane 4.2.3 DataFlash log (bundled fixture)"
$P log info tests/data/flight/ardupilot/center_0003.bin | head -14
echo "== probecal simulate-flight: a 5-minute orbit at 18-20.5 m/s in a 3 m/s wind, real formats"
$P simulate-flight --scenario resources/flights/orbit-laminar.json --biases none --duration 300 \
  -o "$D/flight"
echo "== probecal import calibration: the simulated probe's calibration as probe Spock"
$P probe add Spock --serial SIM-hemisphere --notes "demo flight probe (hemisphere model)" --db "$DB"
$P import calibration "$D/flight/calibration.json" --probe Spock --db "$DB"
sed 's|"file": "calibration.json"|"probe": "Spock", "database": "../probecal.db"|' \
  "$D/flight/flight.json" > "$D/flight/flight-spock.json"
echo "== probecal flight process: align, calibrate (Spock from the library), wind -> NetCDF"
$P flight process --config "$D/flight/flight-spock.json" -o "$D/flight/wind.nc" \
  --csv "$D/flight/wind.csv"
$P flight process --config "$D/flight/flight-spock.json" -o "$D/flight/wind.nc" --json |
  sed -n '/"truth"/,$p' | head -40
if command -v ncdump > /dev/null; then ncdump -h "$D/flight/wind.nc" | sed -n '1,12p'; fi
