// Writing a synthetic flight to disk in the real formats, as a flight folder the pipeline reads:
// the probe DAQ CSV, the VN-300 binary log, the ArduPilot DataFlash log, the iMet-XQ log, the
// sonic CSV, truth.csv (truth_csv.hpp) and flight.json, the flight configuration (schema
// "probecal.flight" v1, flight/flight_config.hpp) naming them with paths relative to its folder.
// The calibration file it names is written by the caller. Every file is written atomically.
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "probecal/core/error.hpp"
#include "probecal/core/sim/synthetic_flight.hpp"

namespace probecal::sim {

struct SyntheticFlightFiles {
  std::string config = "flight.json";
  std::string calibration = "calibration.json";
  std::string probe_daq = "probe_daq.csv";
  std::string ins = "ins.vn300";
  std::string autopilot = "autopilot.bin";
  std::string ptu = "imet.txt";
  std::string sonic = "sonic.csv";  // unused when the flight has no sonic samples
  std::string truth = "truth.csv";
};

// The flight configuration document of `flight` with the file names of `names`.
nlohmann::json FlightConfigJson(const SyntheticFlight& flight, const SyntheticFlightFiles& names);

// Writes every stream, truth.csv and flight.json into `dir` (created if missing).
Status WriteSyntheticFlight(const SyntheticFlight& flight, const std::filesystem::path& dir,
                            const SyntheticFlightFiles& names = {});

}  // namespace probecal::sim
