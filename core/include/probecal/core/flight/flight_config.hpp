// The flight configuration (FLIGHT.json, schema "probecal.flight" v1): which files hold the
// flight's sensor streams, which probe calibration applies, where the probe sits on the aircraft,
// which stream keeps the reference time, and how the streams are aligned and resampled.
// Paths in the file are relative to the file's folder; ParseFlightConfig resolves them.
// docs/flight-config.md documents every member.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "probecal/core/error.hpp"

namespace probecal::flight {

// Where the probe calibration comes from: an exported calibration file, or the probe library
// (probe name and version; version 0 = the latest; database empty = the default library).
struct CalibrationSource {
  std::filesystem::path file;
  std::string probe;
  int version = 0;
  std::filesystem::path database;
  [[nodiscard]] bool FromDatabase() const { return file.empty(); }
};

// Volts -> Pa for one transducer: p = pa_per_volt * (v - zero_offset_v).
struct TransducerScale {
  double pa_per_volt = 0.0;
  double zero_offset_v = 0.0;
};

struct ProbeDaqStream {
  std::filesystem::path file;
  std::string units = "Pa";                                   // "Pa" or "V"
  std::optional<std::array<TransducerScale, 5>> transducers;  // P1..P5, required for "V"
};

struct StreamFile {
  std::filesystem::path file;  // empty: stream absent
  std::string format;          // "vn300", "dataflash", "ulog", "imet-xq", "sonic"
  [[nodiscard]] bool present() const { return !file.empty(); }
};

// The autopilot airspeed's own response, which the probe's alignment models
// (alignment.probe_daq.reference; docs/flight-config.md).
struct ReferenceModel {
  // What each airspeed record averages: auto = since the previous record for DataFlash
  // (ArduPilot 4.x logs the mean of the sensor's samples since its last read) and nothing for
  // ULog; none; since the previous record; or a fixed window of average_s ending at the stamp.
  enum class Average { kAuto, kNone, kSincePreviousRecord, kFixed };
  Average average = Average::kAuto;
  double average_s = 0.0;
  std::optional<double> time_constant_s;  // a first-order lag; empty: estimated
  double max_time_constant_s = 2.0;
  // The pitot this far behind the probe tip along the body x axis (m): it meets the air the probe
  // met distance / airspeed earlier, a pure delay the airspeeds alone cannot tell from the clock.
  double pitot_behind_probe_m = 0.0;
};

// How one stream's clock is tied to the reference clock.
struct StreamAlignment {
  enum class Method { kAuto, kCorrelate, kUtc, kFixed };
  Method method = Method::kAuto;
  double offset_s = 0.0;            // kFixed: stream clock + offset = reference clock
  std::optional<double> drift_ppm;  // a known clock drift (kFixed: 0 unless given); else estimated
  std::optional<double> guess_s;    // centre of the lag search (default: from UTC when known)
  ReferenceModel reference;         // probe_daq only
  bool wind_triangle = true;        // probe_daq: also tie the probe to the INS (FitAirspeedTie)
};

struct AlignmentOptions {
  double max_lag_s = 60.0;       // search half-width around the guess
  double min_correlation = 0.5;  // weaker peaks are errors
  double max_ambiguity = 0.9;    // second peak / first peak above this is an error
  // A constant delay of the autopilot's GPS records after their fix that the UTC tie cannot see
  // (the envelope removes the varying part): the receiver's output latency, if known.
  double gps_record_latency_s = 0.0;
  // The prior spread of a sensor clock's drift against the reference (ApplyDriftPrior): crystal
  // clocks run within tens of ppm. 0: the fitted drifts as they are.
  double clock_drift_prior_ppm = 30.0;
  StreamAlignment probe_daq, ins, ptu;
};

// Where the flight was flown (issue 20): the ground's altitude in the INS's own datum (the VN-300
// reports heights above the WGS-84 ellipsoid), so that heights are shown above ground, and the
// ground reference's height above ground, so that it is drawn at its height; the geoid's
// undulation there (N, the geoid above the ellipsoid, from EGM96/EGM2008) for heights above MSL.
struct FlightSite {
  std::optional<double> ground_altitude_m;   // above the WGS-84 ellipsoid (the INS's datum)
  std::optional<double> reference_height_m;  // the sonic's height above ground
  std::optional<double> geoid_undulation_m;  // N: MSL height = ellipsoidal height - N
};

struct FlightConfig {
  std::filesystem::path source;  // the configuration file itself
  std::string flight_id;
  std::string platform_name;
  CalibrationSource calibration;
  ProbeDaqStream probe_daq;
  StreamFile ins, autopilot, ptu, sonic;
  std::string time_reference = "autopilot";
  std::array<double, 3> lever_arm_m{0.0, 0.0, 0.0};         // CG -> probe tip, body axes
  std::array<double, 3> probe_mounting_deg{0.0, 0.0, 0.0};  // roll, pitch, yaw of probe axes
  double output_rate_hz = 200.0;
  AlignmentOptions alignment;
  std::optional<std::array<double, 2>> time_window_s;  // reference-clock window to process
  FlightSite site;
  std::filesystem::path truth;  // optional truth file of a synthetic flight

  [[nodiscard]] Status Validate() const;
};

inline constexpr std::string_view kFlightConfigSchema = "probecal.flight";
inline constexpr int kFlightConfigVersion = 1;

// Parses a configuration; `source` names the file in errors and anchors relative paths.
Result<FlightConfig> ParseFlightConfig(std::string_view bytes, const std::filesystem::path& source);
Result<FlightConfig> ReadFlightConfig(const std::filesystem::path& path);

}  // namespace probecal::flight
