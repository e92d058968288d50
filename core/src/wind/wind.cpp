#include "probecal/core/wind/wind.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <numbers>

#include "../signal/text.hpp"

namespace probecal::wind {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

void WindOutputs::Resize(std::size_t n) {
  for (auto* c :
       {&north, &east, &down, &eastward, &northward, &upward, &speed, &from_direction_deg}) {
    c->resize(n);
  }
}

double FromDirectionDeg(double east, double north) {
  if (!std::isfinite(east) || !std::isfinite(north) || (east == 0.0 && north == 0.0)) return kNaN;
  // The wind blows towards (east, north); it comes from the opposite bearing.
  double d = std::atan2(-east, -north) * (180.0 / std::numbers::pi);
  if (d < 0.0) d += 360.0;
  if (d >= 360.0) d -= 360.0;
  return d;
}

Status ComputeWind(const WindInputs& in, WindOutputs& out) {
  const std::size_t n = in.size();
  for (auto s : {in.ve, in.vd, in.yaw_deg, in.pitch_deg, in.roll_deg, in.u, in.v, in.w}) {
    if (s.size() != n) {
      return MakeError(
          ErrorCode::kInvalidArgument,
          signal::detail::Str("wind: input arrays differ in length (", n, " vs ", s.size(), ")"));
    }
  }
  const bool rates = !in.p_rad_s.empty() || !in.q_rad_s.empty() || !in.r_rad_s.empty();
  if (rates && (in.p_rad_s.size() != n || in.q_rad_s.size() != n || in.r_rad_s.size() != n)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "wind: body rates p, q, r must all be empty or as long as the velocities");
  }
  if (!in.lever_arm_m.allFinite()) {
    return MakeError(ErrorCode::kInvalidArgument, "wind: lever arm is not finite");
  }
  if (!rates && !in.lever_arm_m.isZero(0.0)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "wind: a lever arm needs the body rates p, q, r (BodyRatesFromEulerSeries "
                     "makes them from the attitude series)");
  }
  const Eigen::Matrix3d l_ba = ProbeToBody(in.mounting);
  if (!l_ba.allFinite()) {
    return MakeError(ErrorCode::kInvalidArgument, "wind: probe mounting angles are not finite");
  }
  out.Resize(n);
  const Eigen::Vector3d r_b = in.lever_arm_m;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Matrix3d l_ib = BodyToNed(in.yaw_deg[i] * kDegToRad, in.pitch_deg[i] * kDegToRad,
                                           in.roll_deg[i] * kDegToRad);
    const Eigen::Vector3d u_r_body = l_ba * Eigen::Vector3d(in.u[i], in.v[i], in.w[i]);
    Eigen::Vector3d body = -u_r_body;  // L_IB (omega x r - L_BA U_r), one rotation
    if (rates) {
      body += Eigen::Vector3d(in.p_rad_s[i], in.q_rad_s[i], in.r_rad_s[i]).cross(r_b);
    }
    const Eigen::Vector3d wind = Eigen::Vector3d(in.vn[i], in.ve[i], in.vd[i]) + l_ib * body;
    out.north[i] = wind.x();
    out.east[i] = wind.y();
    out.down[i] = wind.z();
    out.eastward[i] = wind.y();
    out.northward[i] = wind.x();
    out.upward[i] = -wind.z();
    out.speed[i] = std::hypot(wind.x(), wind.y());
    out.from_direction_deg[i] = FromDirectionDeg(wind.y(), wind.x());
  }
  return {};
}

}  // namespace probecal::wind
