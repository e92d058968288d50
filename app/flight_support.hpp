// What the flight commands share: the calibration a FLIGHT.json names (a file, or a probe and
// version of the library) and JSON numbers that may be NaN.
#pragma once

#include <QCommandLineParser>
#include <QStringList>

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "probecal/calibration/calibration_file.hpp"
#include "probecal/calibration/flight_analysis.hpp"
#include "probecal/calibration/probe_store.hpp"
#include "probecal/core/flight/flight_config.hpp"
#include "probecal/core/flight/flight_process.hpp"
#include "probecal/core/flight/streams.hpp"

namespace probecal::app {

// NaN and infinities become null.
nlohmann::json Num(double v);

// The clock offsets of an aligned flight (stream, method, signals, offset, drift, uncertainties,
// the reference's modelled response) and its warnings, for --json.
nlohmann::json ClockOffsetsJson(const flight::AlignedFlight& aligned);

using calibration::ResolvedCalibration;

Result<ResolvedCalibration> ResolveCalibration(const flight::FlightConfig& config,
                                               const QCommandLineParser& parser);

// The provenance of a wind file this run writes: probe, calibration, software, flight, the
// command line, and the corrections applied after the clock offsets and the resampling.
flight::WindProvenance MakeProvenance(const flight::FlightConfig& config,
                                      const ResolvedCalibration& calibration,
                                      const QStringList& arguments,
                                      const std::vector<std::string>& more_corrections = {});

// Every file a flight reads (the configuration, its streams, calibration, library and truth):
// what an output must not replace.
std::vector<std::string> FlightInputs(const flight::FlightConfig& config);

// The NetCDF (altitude on the INS's ellipsoid) and, unless csv_path is empty, the CSV; when the
// CSV fails the NetCDF is removed again: nothing half-written. Errors name the file.
Status WriteWindFiles(const std::string& netcdf_path, const std::string& csv_path,
                      const flight::WindSeries& wind, const flight::WindProvenance& provenance);

// --biases-from AIRCRAFT[:ID] (flight process, flight profile): the stored record of the
// library, or none when the option is not given. Errors name the database and the aircraft.
void AddBiasesFromOption(QCommandLineParser& parser);
Result<std::optional<calibration::AircraftBiasRecord>> StoredBiases(
    const QCommandLineParser& parser);
flight::BiasParameters ToBiases(const calibration::AircraftBiasRecord& record);
std::string DescribeStoredBiases(const calibration::AircraftBiasRecord& record);  // provenance
nlohmann::json StoredBiasesJson(const calibration::AircraftBiasRecord& record);

// probecal flight correct (cmd_flight_correct.cpp) and flight profile (cmd_flight_profile.cpp).
int RunFlightCorrect(const QStringList& arguments);
int RunFlightProfile(const QStringList& arguments);

}  // namespace probecal::app
