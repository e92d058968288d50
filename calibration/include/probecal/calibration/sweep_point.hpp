// One measured point of a calibration sweep, after reduction: the commanded and measured stage
// angles, the flow angles, per-channel statistics of the zero-corrected pressures, the tunnel
// conditions, and when it was taken. This is the unit that is committed to the store: a point is
// either in the database completely (with its raw samples) or not at all.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "probecal/traverse/channel_map.hpp"

namespace probecal::calibration {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct ChannelStatistics {
  double mean = kNaN;  // Pa, zero-corrected, after outlier rejection
  double std = kNaN;   // sample standard deviation, Pa
  double sem = kNaN;   // standard error of the mean, Pa, with the autocorrelation accounted for
  int n = 0;           // samples kept
  int rejected = 0;    // samples rejected as outliers (median absolute deviation rule)
};

// Tunnel and air state averaged over a point.
struct TunnelState {
  double dynamic_pa = kNaN;     // q
  double static_abs_pa = kNaN;  // absolute static pressure
  double temperature_k = kNaN;
  double relative_humidity = kNaN;  // 0..1
  double density_kg_m3 = kNaN;
  double speed_m_s = kNaN;
  double mach = kNaN;
  double reynolds = kNaN;  // on the probe tip diameter, NaN when the diameter is unknown
};

// kGrid: a point of the plan's grid (fit data); kReference: the drift re-visit of (0, 0);
// kValidation: held out of the fit and used only to judge it (PCF "TstPts", or the plan's
// validation points).
enum class PointKind : int { kGrid = 0, kReference = 1, kValidation = 2 };

struct SweepPoint {
  int index = 0;  // position in the expanded plan (0-based); unique within a sweep
  int pass = 0;   // 0 forward; 1 reverse; 2.. repeats
  PointKind kind = PointKind::kGrid;
  double pitch_deg = 0.0;  // commanded stage angles
  double yaw_deg = 0.0;
  double measured_pitch_deg = kNaN;  // as reported by the controller after the move
  double measured_yaw_deg = kNaN;
  double alpha_deg = kNaN;  // flow angles of the measured stage angles
  double beta_deg = kNaN;
  // By traverse::ChannelRole (P1..P5, total, static, q, supply); roles absent in the rig are n = 0.
  std::array<ChannelStatistics, traverse::kChannelRoleCount> channels{};
  TunnelState tunnel;
  double settle_s = 0.0;         // time spent settling after the move
  double dwell_s = 0.0;          // time spent sampling
  std::int64_t started_ns = 0;   // rig clock at the start of the move
  std::int64_t finished_ns = 0;  // rig clock when sampling ended
  std::uint32_t flags = 0;       // traverse::BlockFlag bits seen while sampling
  std::uint64_t missing_frames = 0;
};

// The raw converted samples of one point, kept so a point can be re-reduced later.
struct RawSamples {
  double rate_hz = 0.0;
  std::uint64_t first_frame = 0;
  // By traverse::ChannelRole; empty for roles the rig does not have.
  std::array<std::vector<double>, traverse::kChannelRoleCount> pa{};

  [[nodiscard]] std::size_t frames() const;
};

// Zero reading (probe covered, tunnel off): offsets by role, subtracted from every sample.
struct ZeroReading {
  enum class When : int { kBefore = 0, kAfter = 1 };
  When when = When::kBefore;
  std::array<ChannelStatistics, traverse::kChannelRoleCount> offsets{};
  std::int64_t taken_ns = 0;
};

}  // namespace probecal::calibration
