#include "probecal/traverse/probe_in_tunnel.hpp"

#include <cmath>
#include <numbers>

#include "probecal/core/units.hpp"

namespace probecal::traverse {

Result<std::unique_ptr<CalibrationReplayProbe>> CalibrationReplayProbe::FromPoints(
    const std::vector<ReplayPoint>& points, std::string name) {
  if (points.size() < 20) {
    return MakeError(ErrorCode::kInvalidArgument, "replay probe: needs at least 20 points");
  }
  std::vector<double> a, b;
  Eigen::MatrixXd values(static_cast<Eigen::Index>(points.size()), 5);
  double max_cone = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const ReplayPoint& p = points[i];
    a.push_back(p.alpha_deg);
    b.push_back(p.beta_deg);
    const auto r = static_cast<Eigen::Index>(i);
    values(r, 0) = p.coefficients.centre;
    values(r, 1) = p.coefficients.right;
    values(r, 2) = p.coefficients.left;
    values(r, 3) = p.coefficients.down;
    values(r, 4) = p.coefficients.up;
    const ConeRoll cr = ConeRollFromFlowAngles(
        FlowAngles{units::DegToRad(p.alpha_deg), units::DegToRad(p.beta_deg)});
    max_cone = std::max(max_cone, units::RadToDeg(cr.cone_rad));
  }
  auto surface = LocalSurface::FromPoints(a, b, std::move(values), InputScaling::FromData(a, b),
                                          std::vector<LocalFitSetting>(5, LocalFitSetting{12, 2}));
  if (!surface) return std::unexpected(surface.error());
  return std::unique_ptr<CalibrationReplayProbe>(
      new CalibrationReplayProbe(std::move(*surface), max_cone, std::move(name)));
}

HolePressures CalibrationReplayProbe::Coefficients(const FlowAngles& angles) const {
  FlowAngles at = angles;
  const ConeRoll cr = ConeRollFromFlowAngles(angles);
  if (units::RadToDeg(cr.cone_rad) > max_cone_deg_) {
    at = FlowAnglesFromConeRoll(ConeRoll{units::DegToRad(max_cone_deg_), cr.roll_rad});
  }
  double v[5];
  surface_.Evaluate(units::RadToDeg(at.alpha_rad), units::RadToDeg(at.beta_rad), v);
  return HolePressures{v[0], v[1], v[2], v[3], v[4]};
}

ProbeInTunnel::ProbeInTunnel(std::shared_ptr<const ProbeModel> probe,
                             std::shared_ptr<MotorPositions> motors, TraverseKinematics kinematics,
                             StageMotors stage, TunnelConditions tunnel,
                             std::vector<SimulatedChannel> channels, int channel_count)
    : probe_(std::move(probe)),
      motors_(std::move(motors)),
      kinematics_(kinematics),
      stage_(stage),
      tunnel_(tunnel),
      channels_(std::move(channels)),
      channel_count_(channel_count),
      stream_(tunnel.seed),
      lagged_(channels_.size(), 0.0) {}

FlowAngles ProbeInTunnel::FlowLocked() const {
  const StageAngles stage{
      stage_.pitch_home_deg + motors_->Get(stage_.pitch_motor) / stage_.pitch_steps_per_degree,
      stage_.yaw_home_deg + motors_->Get(stage_.yaw_motor) / stage_.yaw_steps_per_degree};
  return kinematics_.FlowFromStage(stage);
}

FlowAngles ProbeInTunnel::CurrentFlow() const {
  std::lock_guard lock(mutex_);
  return FlowLocked();
}

void ProbeInTunnel::SetFlow(bool on) {
  std::lock_guard lock(mutex_);
  flow_on_ = on;
}

namespace {

std::uint64_t SplitMix(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31U);
}

}  // namespace

// Counter-based noise: a standard normal value that depends only on (stream, tick, slot), so a
// point's frames get the same noise however many frames came before the point.
double ProbeInTunnel::Noise(std::int64_t tick, int slot) const {
  const std::uint64_t h = SplitMix(stream_ ^ SplitMix(static_cast<std::uint64_t>(tick) * 64U +
                                                      static_cast<std::uint64_t>(slot)));
  const std::uint64_t h2 = SplitMix(h);
  const double u1 = (static_cast<double>(h >> 11U) + 0.5) * 0x1.0p-53;
  const double u2 = static_cast<double>(h2 >> 11U) * 0x1.0p-53;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

void ProbeInTunnel::BeginPoint(std::uint64_t key, Nanoseconds now) {
  std::lock_guard lock(mutex_);
  stream_ = SplitMix(tunnel_.seed ^ SplitMix(key + 1));
  frames_since_begin_ = 0;
  constexpr Nanoseconds kNominalPointTime = std::chrono::seconds(7);
  drift_origin_ = now - static_cast<std::int64_t>(key) * kNominalPointTime;
}

void ProbeInTunnel::Sample(Nanoseconds t, std::span<double> out) {
  std::lock_guard lock(mutex_);
  std::fill(out.begin(), out.end(), 0.0);
  const double ts = ToSeconds(t - drift_origin_);
  // The noise of a frame is keyed by its number since BeginPoint, not by its time: frame times
  // in virtual time may move by a fraction of a millisecond between runs.
  const std::int64_t tick = frames_since_begin_++;
  const double drift =
      1.0 + tunnel_.drift_fraction * std::sin(2.0 * std::numbers::pi * ts / tunnel_.drift_period_s);
  const double q = flow_on_ ? tunnel_.dynamic_pressure_pa * drift *
                                  (1.0 + tunnel_.turbulence_fraction * Noise(tick, 63))
                            : 0.0;
  const HolePressures c = probe_->Coefficients(FlowLocked());
  // Pressures against the transducers' reference, the tunnel static port.
  const double target_by_role[kChannelRoleCount] = {
      q * c.centre, q * c.right, q * c.left, q * c.down, q * c.up, q, 0.0, q, 0.0};
  // Exact first-order lag over the time since the previous sample (none before the first).
  // A sample out of order (earlier than the last) leaves the lagged state as it is.
  const double dt = started_ ? ToSeconds(t - last_) : 0.0;
  double keep = 0.0;
  if (started_ && tunnel_.lag_time_constant_s > 0.0) {
    keep = dt >= 0.0 ? std::exp(-dt / tunnel_.lag_time_constant_s) : 1.0;
  }
  double supply = 5.0;
  for (const auto& ch : channels_) {
    if (ch.role == ChannelRole::kSupply) supply = ch.conversion.nominal_supply;
  }
  for (std::size_t k = 0; k < channels_.size(); ++k) {
    const SimulatedChannel& ch = channels_[k];
    const double target = target_by_role[static_cast<int>(ch.role)];
    lagged_[k] = keep * lagged_[k] + (1.0 - keep) * target;
    if (ch.device_channel < 0 || ch.device_channel >= channel_count_) continue;
    double& slot = out[static_cast<std::size_t>(ch.device_channel)];
    if (ch.role == ChannelRole::kSupply) {
      slot = supply * (1.0 + 1e-4 * Noise(tick, 62));
      continue;
    }
    const double measured =
        lagged_[k] + ch.zero_offset_pa + tunnel_.noise_pa * Noise(tick, static_cast<int>(k));
    slot = ch.conversion.FromPascal(measured, supply);
  }
  if (!started_ || t > last_) last_ = t;
  started_ = true;
}

}  // namespace probecal::traverse
