// The flight side as the workstation and the flight report see it: the calibration a flight
// configuration names (a calibration file, or a probe of the library), the flight loaded,
// aligned and turned into wind, and, when asked, bias-corrected (paper 000), with the evidence
// series: wind before and after, the spectra of the horizontal speed, altitude profiles and the
// comparison with a ground reference when the flight has one. Same core calls as the CLI.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "probecal/calibration/calibration_file.hpp"
#include "probecal/core/bias/bias_correction.hpp"
#include "probecal/core/bias/comparison.hpp"
#include "probecal/core/flight/flight_config.hpp"
#include "probecal/core/flight/flight_process.hpp"
#include "probecal/core/profile/flight_profile.hpp"
#include "probecal/core/progress.hpp"
#include "probecal/core/signal/spectrum.hpp"

namespace probecal::calibration {

struct ResolvedCalibration {
  CalibrationDocument document;
  std::string probe_name, version, source;
};

// The configuration's calibration file, or its library probe (version 0: the latest) from the
// configuration's database, else from `default_database`. Errors name the file or the probe.
Result<ResolvedCalibration> ResolveFlightCalibration(const flight::FlightConfig& config,
                                                     const std::filesystem::path& default_database);

// The height axis of the profiles: above ground (the site's ground altitude in FLIGHT.json; the
// ellipsoid, said so, when it is not given), above MSL (the site's geoid undulation; an error
// without it) or above the WGS-84 ellipsoid (the INS's own datum).
enum class HeightDatum { kGround, kMsl, kEllipsoid };

struct FlightAnalysisOptions {
  bool correct = true;  // estimate the biases and compute the corrected wind
  bias::BiasCorrectionOptions bias;
  std::filesystem::path default_database;
  HeightDatum height_datum = HeightDatum::kGround;
  double reference_average_s = 60.0;
  std::size_t spectrum_segment = 4096;  // samples per Welch segment

  [[nodiscard]] Status Validate() const;
};

struct FlightAnalysis {
  flight::FlightConfig config;
  ResolvedCalibration calibration;
  flight::AlignedFlight aligned;
  flight::WindSeries before;                // no bias correction
  std::optional<flight::WindSeries> after;  // corrected
  std::optional<bias::BiasCorrectionSummary> correction;
  std::optional<flight::SonicSeries> reference;
  std::optional<bias::ReferenceComparison> reference_before, reference_after;
  signal::Spectrum spectrum_before, spectrum_after;  // horizontal speed, log-binned
  // The loiter levels of the flight (as `flight profile` finds them) with their wind before and
  // after the correction; heights are the INS altitude minus height_datum_m, named by
  // height_label. The ground reference's wind over the flight, at its height when it is known.
  std::vector<profile::LevelWind> profile_before, profile_after;
  double height_datum_m = 0.0;
  std::string height_label;
  struct ReferenceWind {
    double speed_mps = 0.0, speed_sd_mps = 0.0, from_direction_deg = 0.0, direction_sd_deg = 0.0;
    std::optional<double> height_m;  // on the profiles' height axis
  };
  std::optional<ReferenceWind> reference_wind;
  std::vector<std::string> notes;  // evidence that could not be computed, and why
};

Result<FlightAnalysis> AnalyseFlight(const std::filesystem::path& config,
                                     const FlightAnalysisOptions& options,
                                     const ProgressCallback& progress = {});

}  // namespace probecal::calibration
