// The simulated wind tunnel: a five-hole probe on the simulated traverse, seen by a simulated
// scanner. Hole pressures come from a probe model at the flow angles the traverse kinematics give
// for the motor positions the simulated controller publishes; the tunnel's q drifts slowly and
// has turbulence, each transducer has noise and a zero offset, and the tubing lags (first order)
// so settling takes real (clock) time. Channels output pascals or a sensor's volts.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <vector>

#include "probecal/core/coefficients.hpp"
#include "probecal/core/error.hpp"
#include "probecal/core/flow_angles.hpp"
#include "probecal/core/local_surface.hpp"
#include "probecal/core/potential_flow_probe.hpp"
#include "probecal/traverse/channel_map.hpp"
#include "probecal/traverse/simulated_signals.hpp"
#include "probecal/traverse/traverse_kinematics.hpp"

namespace probecal::traverse {

// Non-dimensional hole pressures (P_hole - Ps) / q by role, at flow angles.
class ProbeModel {
 public:
  virtual ~ProbeModel() = default;
  [[nodiscard]] virtual HolePressures Coefficients(const FlowAngles& angles) const = 0;
  [[nodiscard]] virtual std::string name() const = 0;
};

class HemisphereProbe final : public ProbeModel {
 public:
  explicit HemisphereProbe(double hole_angle_deg = 45.0) : model_(hole_angle_deg) {}
  [[nodiscard]] HolePressures Coefficients(const FlowAngles& angles) const override {
    return model_.Pressures(angles, 1.0, 0.0);
  }
  [[nodiscard]] std::string name() const override { return "potential-flow hemisphere"; }

 private:
  HemisphereProbeModel model_;
};

// A real probe replayed from its calibration points: (P_hole - Ps)/q at each calibrated flow
// angle, interpolated by local weighted least squares. Beyond the calibrated cone the angles are
// held at the cone limit (same roll).
struct ReplayPoint {
  double alpha_deg = 0.0;
  double beta_deg = 0.0;
  HolePressures coefficients;  // (P_hole - Ps) / q by role
};

class CalibrationReplayProbe final : public ProbeModel {
 public:
  static Result<std::unique_ptr<CalibrationReplayProbe>> FromPoints(
      const std::vector<ReplayPoint>& points, std::string name);
  [[nodiscard]] HolePressures Coefficients(const FlowAngles& angles) const override;
  [[nodiscard]] std::string name() const override { return name_; }
  [[nodiscard]] double max_cone_deg() const { return max_cone_deg_; }

 private:
  CalibrationReplayProbe(LocalSurface surface, double max_cone_deg, std::string name)
      : surface_(std::move(surface)), max_cone_deg_(max_cone_deg), name_(std::move(name)) {}
  LocalSurface surface_;
  double max_cone_deg_;
  std::string name_;
};

struct TunnelConditions {
  double dynamic_pressure_pa = 600.0;
  double static_pressure_pa = 101325.0;  // absolute
  double temperature_k = 293.15;
  double drift_fraction = 0.005;  // slow sinusoidal drift of q, amplitude as a fraction
  double drift_period_s = 90.0;
  double turbulence_fraction = 0.002;  // rms of the fast fluctuation of q
  double noise_pa = 0.3;               // rms transducer noise
  double lag_time_constant_s = 0.15;   // tube + transducer, first order
  std::uint64_t seed = 1;
};

// Where the probe sits: motor positions (steps) -> stage angles (deg).
struct StageMotors {
  int pitch_motor = 1;
  int yaw_motor = 2;
  double pitch_steps_per_degree = 1.0 / 0.36;
  double yaw_steps_per_degree = 1.0 / 0.36;
  double pitch_home_deg = 0.0;  // stage reading at motor position 0
  double yaw_home_deg = 0.0;
};

struct SimulatedChannel {
  ChannelRole role = ChannelRole::kP1;
  int device_channel = 0;
  ChannelConversion conversion;  // what the sensor outputs (identity: pascals)
  double zero_offset_pa = 0.0;
};

class ProbeInTunnel final : public SimulatedSignals {
 public:
  ProbeInTunnel(std::shared_ptr<const ProbeModel> probe, std::shared_ptr<MotorPositions> motors,
                TraverseKinematics kinematics, StageMotors stage, TunnelConditions tunnel,
                std::vector<SimulatedChannel> channels, int channel_count);

  [[nodiscard]] int channels() const override { return channel_count_; }
  void Sample(Nanoseconds t, std::span<double> out) override;

  // The flow angles the probe sees now (for tests and status displays).
  [[nodiscard]] FlowAngles CurrentFlow() const;

  // Tunnel off / probe covered (false): q is zero, the transducers read their zero offsets
  // plus noise. For zero readings.
  void SetFlow(bool on);
  // Makes what follows a function of (seed, key) and the time since `now` only: the noise of the
  // n-th frame from now is a fixed function of (seed, key, n), and the drift phase is that of
  // `key` nominal points into a run. A sweep calls it at each point, so a resumed sweep measures
  // what an uninterrupted one would have.
  void BeginPoint(std::uint64_t key, Nanoseconds now);

 private:
  [[nodiscard]] FlowAngles FlowLocked() const;

  std::shared_ptr<const ProbeModel> probe_;
  std::shared_ptr<MotorPositions> motors_;
  TraverseKinematics kinematics_;
  StageMotors stage_;
  TunnelConditions tunnel_;
  std::vector<SimulatedChannel> channels_;
  int channel_count_;
  mutable std::mutex mutex_;
  [[nodiscard]] double Noise(std::int64_t tick, int slot) const;
  std::uint64_t stream_;  // noise stream of the current point
  std::int64_t frames_since_begin_ = 0;
  std::vector<double> lagged_;  // per simulated channel, Pa
  bool started_ = false;
  bool flow_on_ = true;
  Nanoseconds last_{0};
  Nanoseconds drift_origin_{0};  // drift phase = time since this
};

}  // namespace probecal::traverse
