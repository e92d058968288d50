// The wind of one flight segment as a fast function of the biases of paper 000 (Eqs. 7-11),
//     U(t) = U_S + L_IB(theta_m + dtheta, phi_m + dphi, gamma_m + dgamma) (omega x r
//            - sqrt(zeta) L_BA U_r(t_m + dt)),
// for the optimisers of the bias correction. The calibration is applied once (Q = zeta Q_m only
// scales |U_r|; the flow angles stay); a time shift re-interpolates U_r by Catmull-Rom cubics,
// which are C1 in dt, so the joint least-squares solve has an exact derivative. Evaluate gives
// the ENU wind over the segment and, on request, its derivatives with respect to each bias.
// ComputeFlightWind(bias) remains the reference (it re-interpolates the pressures themselves);
// the two agree to interpolation error (tests/core/bias). Subset() gives a cheaper problem over
// every k-th sample or a window of the segment, sharing the probe record: the shift stays in
// the full-rate index space, so dt keeps its sub-sample resolution on a strided subset.
#pragma once

#include <array>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "probecal/core/error.hpp"
#include "probecal/core/flight/flight_process.hpp"

namespace probecal::bias {

using flight::BiasParameters;

// Indices of the bias parameters in Jacobians, covariance matrices and bound arrays.
enum Parameter { kDeltaTheta = 0, kDeltaPhi = 1, kDeltaGamma = 2, kZeta = 3, kDeltaT = 4 };
inline constexpr int kParameters = 5;
std::array<double, kParameters> ToArray(const BiasParameters& b);
BiasParameters FromArray(const std::array<double, kParameters>& x);

// The wind over the segment (ENU, m/s; NaN where the probe had no valid flow) and, when asked,
// d(component)/d(parameter) per degree, per unit zeta and per second.
struct SegmentWind {
  std::vector<double> east, north, up;
  std::array<std::vector<double>, kParameters> d_east, d_north, d_up;
  bool has_jacobian = false;
  [[nodiscard]] std::size_t size() const { return east.size(); }
};

class BiasProblem {
 public:
  // The segment is [begin, end) of the aligned output samples; it is shrunk, with a note, so a
  // shift of up to max_abs_dt_s stays inside the probe record.
  static Result<BiasProblem> Build(const flight::FlightConfig& config,
                                   const flight::AlignedFlight& aligned,
                                   const ProbeCalibration& calibration, std::size_t begin,
                                   std::size_t end, double max_abs_dt_s);

  // Samples of this problem; the aligned indices it covers are [begin, end) at every stride-th.
  [[nodiscard]] std::size_t size() const { return time_s_.size(); }
  [[nodiscard]] std::size_t begin() const { return begin_; }
  [[nodiscard]] std::size_t end() const { return begin_ + (size() - 1) * stride_ + 1; }
  [[nodiscard]] std::size_t stride() const { return stride_; }
  // The rate of this problem's samples (the aligned rate over the stride).
  [[nodiscard]] double rate_hz() const { return rate_hz_ / static_cast<double>(stride_); }

  // Every `stride`-th sample of [offset, offset + count) of this problem (clamped; stride >= 1).
  [[nodiscard]] BiasProblem Subset(std::size_t offset, std::size_t count, std::size_t stride) const;
  [[nodiscard]] const std::vector<std::string>& notes() const { return notes_; }
  // The aircraft's ground velocity (ENU) and heading over the segment.
  [[nodiscard]] std::span<const double> aircraft_east() const { return ve_; }
  [[nodiscard]] std::span<const double> aircraft_north() const { return vn_; }
  [[nodiscard]] std::span<const double> time_s() const { return time_s_; }
  [[nodiscard]] std::span<const double> yaw_deg() const { return yaw_deg_; }
  [[nodiscard]] std::span<const double> altitude_m() const { return alt_m_; }

  // Fills `out` (resized, capacity kept) with the wind for `bias` over the first `limit`
  // samples of the segment (0: all).
  Status Evaluate(const BiasParameters& bias, SegmentWind& out, bool jacobian = false,
                  std::size_t limit = 0) const;

 private:
  BiasProblem() = default;
  std::size_t begin_ = 0, stride_ = 1;
  double rate_hz_ = 200.0;  // of the aligned flight
  // Whole flight: the probe's relative velocity in body axes (L_BA U_r), for the shift; shared
  // by the subsets.
  std::shared_ptr<const std::array<std::vector<double>, 3>> relative_body_;
  // Segment: measured attitude (cosines and sines), INS velocity (NED), omega x r (body).
  std::array<std::vector<double>, 3> cos_, sin_;  // yaw, pitch, roll
  std::vector<double> vn_, ve_, vd_;
  std::array<std::vector<double>, 3> lever_;
  std::vector<double> time_s_, yaw_deg_, alt_m_;
  std::vector<std::string> notes_;
};

}  // namespace probecal::bias
