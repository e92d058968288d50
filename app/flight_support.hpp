// What the flight commands share: the calibration a FLIGHT.json names (a file, or a probe and
// version of the library) and JSON numbers that may be NaN.
#pragma once

#include <QCommandLineParser>
#include <QStringList>

#include <nlohmann/json.hpp>
#include <string>

#include "probecal/calibration/calibration_file.hpp"
#include "probecal/core/flight/flight_config.hpp"

namespace probecal::app {

// NaN and infinities become null.
nlohmann::json Num(double v);

struct ResolvedCalibration {
  calibration::CalibrationDocument document;
  std::string probe_name, version, source;
};

Result<ResolvedCalibration> ResolveCalibration(const flight::FlightConfig& config,
                                               const QCommandLineParser& parser);

// probecal flight correct (cmd_flight_correct.cpp).
int RunFlightCorrect(const QStringList& arguments);

}  // namespace probecal::app
