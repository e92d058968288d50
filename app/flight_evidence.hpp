// The evidence `flight correct` adds to its report (issue 6), as paper 000 shows it: the ground
// reference comparison before and after, altitude-binned profiles before and after, the Monte
// Carlo wind uncertainty; and with --evidence DIR the series behind the figures as CSV files
// (wind and yaw before and after, the spectra of the horizontal speed, the profiles).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "probecal/core/bias/comparison.hpp"
#include "probecal/core/flight/streams.hpp"

namespace probecal::app {

struct EvidenceInput {
  const flight::WindSeries* before = nullptr;
  const flight::WindSeries* after = nullptr;
  const flight::SonicSeries* reference = nullptr;      // may be null
  const bias::WindUncertainty* uncertainty = nullptr;  // may be null
  double output_rate_hz = 200.0;
  double profile_bin_m = 10.0;
  double reference_average_s = 60.0;
  std::optional<double> orbit_frequency_hz;
};

// "reference", "profile" and "wind_uncertainty" members (each left out, with a note in
// "evidence_notes", when it cannot be computed).
nlohmann::json EvidenceJson(const EvidenceInput& in);

// Writes wind_before_after.csv, spectrum.csv and profile.csv into `dir` (created); each file
// atomically, and on an error the files already written are removed again. Errors name the file.
Status WriteEvidenceFiles(const std::string& dir, const EvidenceInput& in);

}  // namespace probecal::app
