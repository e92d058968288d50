// Pieces of the flight pipeline shared by its stages (not a public header).
#pragma once

#include <array>
#include <optional>
#include <span>
#include <vector>

#include "probecal/core/flight/flight_process.hpp"

namespace probecal::flight {

// GPS time (seconds since 1980-01-06, no leap seconds) -> Unix seconds (UTC).
double GpsToUnix(double gps_s);

// UTC minus autopilot boot time: the median over the GPS records with a fix (robust against a
// record logged late), else the autopilot's own value; nullopt without any GPS time.
std::optional<double> UtcMinusBoot(const AutopilotSeries& autopilot);

// |U_r| of the probe from the aligned flight's pressure grid (calibration conditions).
Result<std::vector<double>> ProbeAirspeed(const AlignedFlight& aligned,
                                          std::span<const double> grid,
                                          const ProbeCalibration& calibration);

// INS channels at aligned.time_s (stream time = reference time - offset).
Status ResampleIns(const InsSeries& ins, double offset_s, AlignedFlight& aligned);

// PTU pressure, temperature and humidity at aligned.time_s (PTU clock = reference - offset).
Status ResamplePtu(const PtuSeries& ptu, double offset_s, AlignedFlight& aligned);

// Probe pressures at reference times `t` shifted by dt (paper 000 Eq. 11).
Status ProbePressuresAt(const AlignedFlight& aligned, double offset_s, double delta_t_s,
                        std::array<std::vector<double>, 6>& holes);

}  // namespace probecal::flight
