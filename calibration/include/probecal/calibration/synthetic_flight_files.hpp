// A synthetic flight on disk, complete: every sensor file, truth.csv and FLIGHT.json
// (sim::WriteSyntheticFlight), plus calibration.json, a calibration of the simulated probe made
// the way a wind tunnel would make it (model_calibration.hpp: the same hemisphere model the
// simulation used for the hole pressures). `probecal simulate-flight` and the flight tests use it.
#pragma once

#include <filesystem>

#include "probecal/calibration/calibration_file.hpp"
#include "probecal/calibration/fit.hpp"
#include "probecal/core/sim/flight_files.hpp"
#include "probecal/core/sim/synthetic_flight.hpp"

namespace probecal::calibration {

// The calibration of the simulation's probe (its hole angle), fitted on a +-24 deg grid at
// 12-27 m/s.
Result<FitResult> CalibrateSimulatedProbe(const sim::FlightSimulationOptions& options);

// Writes the calibration first, then the flight; on error the Error names the file.
Result<FitResult> WriteSyntheticFlightFiles(const sim::SyntheticFlight& flight,
                                            const std::filesystem::path& dir,
                                            const Provenance& provenance,
                                            const sim::SyntheticFlightFiles& names = {});

}  // namespace probecal::calibration
