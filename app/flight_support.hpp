// What the flight commands share: the calibration a FLIGHT.json names (a file, or a probe and
// version of the library) and JSON numbers that may be NaN.
#pragma once

#include <QCommandLineParser>
#include <QStringList>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "probecal/calibration/calibration_file.hpp"
#include "probecal/core/flight/flight_config.hpp"
#include "probecal/core/flight/streams.hpp"

namespace probecal::app {

// NaN and infinities become null.
nlohmann::json Num(double v);

struct ResolvedCalibration {
  calibration::CalibrationDocument document;
  std::string probe_name, version, source;
};

Result<ResolvedCalibration> ResolveCalibration(const flight::FlightConfig& config,
                                               const QCommandLineParser& parser);

// The provenance of a wind file this run writes: probe, calibration, software, flight, the
// command line, and the corrections applied after the clock offsets and the resampling.
flight::WindProvenance MakeProvenance(const flight::FlightConfig& config,
                                      const ResolvedCalibration& calibration,
                                      const QStringList& arguments,
                                      const std::vector<std::string>& more_corrections = {});

// The NetCDF (altitude on the INS's ellipsoid) and, unless csv_path is empty, the CSV; when the
// CSV fails the NetCDF is removed again: nothing half-written. Errors name the file.
Status WriteWindFiles(const std::string& netcdf_path, const std::string& csv_path,
                      const flight::WindSeries& wind, const flight::WindProvenance& provenance);

// probecal flight correct (cmd_flight_correct.cpp).
int RunFlightCorrect(const QStringList& arguments);

}  // namespace probecal::app
