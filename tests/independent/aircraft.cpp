// SPDX-License-Identifier: GPL-3.0-or-later
#include "aircraft.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "turbulence.hpp"

namespace indep {

Sample History::At(double t) const {
  double x = (t - t0) / step;
  x = std::clamp(x, 0.0, static_cast<double>(samples.size() - 1));
  size_t i = std::min(static_cast<size_t>(x), samples.size() - 2);
  double f = x - static_cast<double>(i);
  double a[kSampleDoubles], b[kSampleDoubles];
  std::memcpy(a, &samples[i], sizeof a);
  std::memcpy(b, &samples[i + 1], sizeof b);
  for (size_t k = 0; k < kSampleDoubles; ++k) a[k] += f * (b[k] - a[k]);
  Sample s;
  std::memcpy(&s, a, sizeof s);
  return s;
}

namespace {

struct Airframe {  // ~3 kg, 2 m span, cruise 18 m/s at ~3 deg angle of attack
  double m = 3.0, S = 0.55, b = 2.0, c = 0.28;
  Vec3 inertia{0.18, 0.22, 0.36};
  double CL0 = 0.03, CLa = 5.0, CLq = 3.5, CD0 = 0.028, K = 0.055, CDb = 0.1;
  double CYb = -0.35, CYdr = 0.10;
  double Cm0 = 0.04, Cma = -0.8, Cmq = -9.0, Cmde = -0.9;
  double Clb = -0.06, Clp = -0.45, Clr = 0.08, Clda = 0.22, Cldr = 0.005;
  double Cnb = 0.07, Cnp = -0.03, Cnr = -0.12, Cnda = -0.008, Cndr = 0.06;
  double tau_thrust = 0.25, tau_servo = 0.03, thrust_max = 22.0, surface_max = 25.0 * kDeg;
};

using State = Eigen::Matrix<double, 16, 1>;
enum { kPos = 0, kVel = 3, kEul = 6, kRate = 9, kThrust = 12, kDe = 13, kDa = 14, kDr = 15 };
struct Controls {
  double thrust = 0, de = 0, da = 0, dr = 0;
};
struct AirData {
  double V, alpha, beta, rho, qbar;
};

AirData AirDataAt(const State& x, const Vec3& wind, const Atmosphere& atmo) {
  Mat3 R = BodyToNed(x[kEul], x[kEul + 1], x[kEul + 2]);
  Vec3 vb = R.transpose() * (x.segment<3>(kVel) - wind);
  AirData d;
  d.V = std::max(vb.norm(), 1.0);
  d.alpha = std::atan2(vb.z(), vb.x());
  d.beta = std::asin(std::clamp(vb.y() / d.V, -1.0, 1.0));
  d.rho = atmo.Rho(-x[kPos + 2]);
  d.qbar = 0.5 * d.rho * d.V * d.V;
  return d;
}

State Derivative(const Airframe& a, const State& x, const Controls& u, const Vec3& wind, const Atmosphere& atmo) {
  double phi = x[kEul], th = x[kEul + 1], psi = x[kEul + 2];
  Mat3 R = BodyToNed(phi, th, psi);
  Vec3 vb = R.transpose() * (x.segment<3>(kVel) - wind);
  AirData ad = AirDataAt(x, wind, atmo);
  double V = ad.V, qS = ad.qbar * a.S;
  Vec3 w = x.segment<3>(kRate);
  double ph = w.x() * a.b / (2 * V), qh = w.y() * a.c / (2 * V), rh = w.z() * a.b / (2 * V);
  double de = x[kDe], da = x[kDa], dr = x[kDr];
  double CL = a.CL0 + a.CLa * ad.alpha + a.CLq * qh;
  double CD = a.CD0 + a.K * CL * CL + a.CDb * ad.beta * ad.beta;
  double CY = a.CYb * ad.beta + a.CYdr * dr;
  Vec3 vhat = vb / vb.norm();
  Vec3 lift_dir = Vec3::UnitY().cross(vhat).normalized();
  Vec3 F = qS * (CL * lift_dir - CD * vhat + CY * Vec3::UnitY()) + Vec3(x[kThrust], 0, 0);
  Vec3 M(qS * a.b * (a.Clb * ad.beta + a.Clp * ph + a.Clr * rh + a.Clda * da + a.Cldr * dr),
         qS * a.c * (a.Cm0 + a.Cma * ad.alpha + a.Cmq * qh + a.Cmde * de),
         qS * a.b * (a.Cnb * ad.beta + a.Cnp * ph + a.Cnr * rh + a.Cnda * da + a.Cndr * dr));
  State d;
  d.segment<3>(kPos) = x.segment<3>(kVel);
  d.segment<3>(kVel) = R * F / a.m + Vec3(0, 0, kG);
  double sp = std::sin(phi), cp = std::cos(phi), ct = std::cos(th), tt = std::tan(th);
  d[kEul] = w.x() + (w.y() * sp + w.z() * cp) * tt;
  d[kEul + 1] = w.y() * cp - w.z() * sp;
  d[kEul + 2] = (w.y() * sp + w.z() * cp) / ct;
  d.segment<3>(kRate) = (M - w.cross(a.inertia.cwiseProduct(w))).cwiseQuotient(a.inertia);
  d[kThrust] = (u.thrust - x[kThrust]) / a.tau_thrust;
  d[kDe] = (u.de - de) / a.tau_servo;
  d[kDa] = (u.da - da) / a.tau_servo;
  d[kDr] = (u.dr - dr) / a.tau_servo;
  return d;
}

// ArduPlane-like loops at 100 Hz. The autopilot knows its attitude, rates, ground velocity,
// position, its (filtered) airspeed and sideslip (lateral accelerometer), not the wind.
struct Autopilot {
  double speed_filt = 18.0, roll_cmd = 0.0, pitch_cmd = 0.0, course_cmd = 0.0;
  double i_roll = 0, i_pitch = 0, i_height = 0, i_speed = 0, i_beta = 0;

  Controls Update(const Airframe& a, const Scenario& sc, double t, double dt, const State& x, const AirData& ad) {
    Controls u;
    speed_filt = LagStep(speed_filt, ad.V, dt, 0.3);
    double V = std::max(speed_filt, 8.0);
    double phi = x[kEul], th = x[kEul + 1];
    // Lateral: path guidance -> lateral acceleration -> bank demand (45 deg, 45 deg/s limits).
    double vn = x[kVel], ve = x[kVel + 1];
    GuidanceCmd g = Guide(sc, x[kPos], x[kPos + 1], vn, ve);
    double course = std::atan2(ve, vn), vg = std::hypot(vn, ve);
    course_cmd = g.course;
    double acc = g.accel_ff + 0.6 * vg * WrapPi(g.course - course);
    double bank = std::clamp(std::atan(acc / kG), -45.0 * kDeg, 45.0 * kDeg);
    double max_step = 45.0 * kDeg * dt;
    roll_cmd += std::clamp(bank - roll_cmd, -max_step, max_step);
    double e_roll = roll_cmd - phi;
    i_roll = std::clamp(i_roll + e_roll * dt, -0.3, 0.3);
    u.da = 0.4 * e_roll + 0.1 * i_roll - 0.02 * x[kRate];
    i_beta = std::clamp(i_beta + ad.beta * dt, -0.3, 0.3);
    u.dr = 0.8 * ad.beta + 1.5 * i_beta;
    // Longitudinal: height by pitch, with turn compensation.
    double h_cmd, hdot_cmd;
    sc.HeightCmd(t, &h_cmd, &hdot_cmd);
    double h = -x[kPos + 2], hdot = -x[kVel + 2];
    double gamma_cmd = std::asin(std::clamp(hdot_cmd / V, -0.5, 0.5));
    double qbar = 0.5 * ad.rho * V * V;
    double cl_need = a.m * kG / (qbar * a.S * std::cos(phi));
    double alpha_est = (cl_need - a.CL0) / a.CLa * 1.1;  // the autopilot's own, imperfect model
    double e_h = std::clamp(h_cmd - h, -15.0, 15.0);
    i_height = std::clamp(i_height + 0.004 * e_h * dt, -0.1, 0.1);
    pitch_cmd = std::clamp(alpha_est + gamma_cmd + 0.02 * e_h + 0.04 * (hdot_cmd - hdot) + i_height,
                           -20.0 * kDeg, 20.0 * kDeg);
    double e_pitch = pitch_cmd - th;
    i_pitch = std::clamp(i_pitch + e_pitch * dt, -0.3, 0.3);
    double q_turn = kG * std::tan(phi) / V * std::sin(phi);
    u.de = -(1.5 * e_pitch + 0.8 * i_pitch) + 0.15 * (x[kRate + 1] - q_turn);
    // Airspeed by thrust.
    double v_cmd = sc.AirspeedCmd(t);
    double e_v = v_cmd - speed_filt;
    double thrust_ff = 0.5 * ad.rho * v_cmd * v_cmd * a.S * (a.CD0 + a.K * cl_need * cl_need) +
                       a.m * kG * std::sin(gamma_cmd);
    double thrust = thrust_ff + 2.0 * e_v + 0.5 * i_speed;
    if (thrust > 0.0 && thrust < a.thrust_max) i_speed = std::clamp(i_speed + e_v * dt, -20.0, 20.0);
    u.thrust = std::clamp(thrust, 0.0, a.thrust_max);
    u.de = std::clamp(u.de, -a.surface_max, a.surface_max);
    u.da = std::clamp(u.da, -a.surface_max, a.surface_max);
    u.dr = std::clamp(u.dr, -a.surface_max, a.surface_max);
    return u;
  }
};

State InitialState(const Airframe& a, const Scenario& sc) {
  double n, e, course;
  if (!sc.racetrack) {
    double eta = sc.orbit_start_angle;
    n = sc.radius * std::cos(eta);
    e = sc.radius * std::sin(eta);
    course = eta + sc.direction * kPi / 2;
  } else {
    double ax = std::cos(sc.track_axis_rad), ay = std::sin(sc.track_axis_rad);
    double off = -sc.direction * sc.radius;
    n = -0.4 * sc.leg_length * ax - off * ay;
    e = -0.4 * sc.leg_length * ay + off * ax;
    course = sc.track_axis_rad;
  }
  double h = sc.level_heights.front(), V = sc.AirspeedCmd(-sc.warmup);
  double rho = sc.atmo.Rho(h), qS = 0.5 * rho * V * V * a.S;
  double alpha = (a.m * kG / qS - a.CL0) / a.CLa;
  State x = State::Zero();
  x[kPos] = n;
  x[kPos + 1] = e;
  x[kPos + 2] = -h;
  x[kEul + 1] = alpha;
  x[kEul + 2] = course;
  Mat3 R = BodyToNed(0, alpha, course);
  x.segment<3>(kVel) = R * Vec3(V * std::cos(alpha), 0, V * std::sin(alpha)) + sc.wind.At(h);
  double cl = a.m * kG / qS;
  x[kThrust] = qS * (a.CD0 + a.K * cl * cl);
  x[kDe] = -(a.Cm0 + a.Cma * alpha) / a.Cmde;
  return x;
}

}  // namespace

History Simulate(const Scenario& sc, const ProbeModel& probe, double t_keep, double t_end) {
  const Airframe a;
  const double h = 1e-3;
  const int ap_every = 10;
  const double t_start = -sc.warmup;
  Vec3 wind_to = sc.wind.At(sc.wind.h_ref);
  DrydenTurbulence dryden(sc.turb, std::atan2(wind_to.y(), wind_to.x()), sc.start_unix_ns);
  std::vector<Vec3> gust;  // turbulence at the probe tip, one per step from t_start
  gust.reserve(static_cast<size_t>((t_end - t_start) / h) + 2);
  auto gust_at = [&](double t) -> Vec3 {
    double x = std::clamp((t - t_start) / h, 0.0, static_cast<double>(gust.size() - 1));
    size_t i = static_cast<size_t>(x);
    if (i + 1 >= gust.size()) return gust.back();
    double f = x - static_cast<double>(i);
    return gust[i] + f * (gust[i + 1] - gust[i]);
  };

  State x = InitialState(a, sc);
  Autopilot ap;
  Controls u;
  History hist;
  hist.t0 = t_start + h * std::ceil((t_keep - t_start) / h - 1e-9);
  hist.step = h;
  hist.samples.reserve(static_cast<size_t>((t_end - hist.t0) / h) + 2);
  gust.push_back(dryden.Step(h, 18.0, sc.level_heights.front()));
  double V = 18.0;
  double p_ref = sc.atmo.P(-x[kPos + 2]);
  double im_p = p_ref, im_t = sc.atmo.T(-x[kPos + 2]), im_rh = sc.atmo.RH(-x[kPos + 2]), im_th = im_t;
  const long steps = std::lround((t_end - t_start) / h);
  for (long k = 0; k < steps; ++k) {
    double t = t_start + k * h;
    double height = -x[kPos + 2];
    gust.push_back(dryden.Step(h, V, height));
    auto wind_cg = [&](double tt) { return Vec3(sc.wind.At(height) + gust_at(tt - kProbeLever.x() / V)); };
    if (k % ap_every == 0) u = ap.Update(a, sc, t, h * ap_every, x, AirDataAt(x, wind_cg(t), sc.atmo));
    Vec3 w0 = wind_cg(t), w1 = wind_cg(t + h / 2), w2 = wind_cg(t + h);
    State k1 = Derivative(a, x, u, w0, sc.atmo);
    State k2 = Derivative(a, x + h / 2 * k1, u, w1, sc.atmo);
    State k3 = Derivative(a, x + h / 2 * k2, u, w1, sc.atmo);
    State k4 = Derivative(a, x + h * k3, u, w2, sc.atmo);
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    t += h;

    // Truth at the new time.
    Mat3 R = BodyToNed(x[kEul], x[kEul + 1], x[kEul + 2]);
    Vec3 vel = x.segment<3>(kVel), w = x.segment<3>(kRate);
    double h_cg = -x[kPos + 2];
    AirData ad = AirDataAt(x, wind_cg(t), sc.atmo);
    V = ad.V;
    Sample s{};
    s.t = t;
    s.pn = x[kPos], s.pe = x[kPos + 1], s.pd = x[kPos + 2];
    s.vn = vel.x(), s.ve = vel.y(), s.vd = vel.z();
    s.roll = x[kEul], s.pitch = x[kEul + 1], s.yaw = x[kEul + 2];
    s.p = w.x(), s.q = w.y(), s.r = w.z();
    // Probe tip: U_r = U_tip - W_tip.
    double h_tip = h_cg - (R * kProbeLever).z();
    Vec3 wind_tip = sc.wind.At(h_tip) + gust_at(t);
    Vec3 ur = R.transpose() * (vel + R * w.cross(kProbeLever) - wind_tip);
    s.wn = wind_tip.x(), s.we = wind_tip.y(), s.wd = wind_tip.z();
    s.alpha = std::atan2(ur.z(), ur.x());
    s.beta = std::atan2(ur.y(), ur.x());
    s.tas = ur.norm();
    s.ps_tip = sc.atmo.P(h_tip);
    s.temp = sc.atmo.T(h_tip);
    s.rh = sc.atmo.RH(h_tip);
    s.rho = MoistDensity(s.ps_tip, s.temp, s.rh);
    s.qdyn = 0.5 * s.rho * s.tas * s.tas;
    double qc = ImpactPressure(s.ps_tip, s.rho, s.tas);
    auto cp = probe.Cp(ur / s.tas);
    for (int i = 0; i < 5; ++i) s.dp[i] = cp[i] * qc;
    // Reference line: a fuselage static port (-1 % q position error) through a 0.5 s volume lag.
    p_ref = LagStep(p_ref, sc.atmo.P(h_cg) - 0.01 * ad.qbar, h, 0.5);
    s.p_ref = p_ref;
    // Pitot-static: total head insensitive to small angles, static holes +1.5 % q.
    Vec3 wind_pitot = sc.wind.At(h_cg) + gust_at(t - (kProbeLever.x() - kPitotLever.x()) / V);
    Vec3 up = R.transpose() * (vel + R * w.cross(kPitotLever) - wind_pitot);
    double vp = up.norm(), sin2 = 1.0 - up.x() * up.x() / (vp * vp);
    double ps_cg = sc.atmo.P(h_cg);
    s.dp_pitot = ImpactPressure(ps_cg, ad.rho, vp) * (1.0 - 0.5 * sin2 * sin2) - 0.015 * 0.5 * ad.rho * vp * vp;
    s.p_baro = ps_cg - 0.02 * ad.qbar;  // inside the fuselage
    s.roll_cmd = ap.roll_cmd, s.pitch_cmd = ap.pitch_cmd, s.course_cmd = ap.course_cmd;
    im_p = LagStep(im_p, ps_cg, h, 0.3);
    im_t = LagStep(im_t, sc.atmo.T(h_cg), h, 2.0);
    im_rh = LagStep(im_rh, sc.atmo.RH(h_cg), h, 5.0);
    im_th = LagStep(im_th, sc.atmo.T(h_cg), h, 8.0);
    s.imet_p = im_p, s.imet_t = im_t, s.imet_rh = im_rh, s.imet_th = im_th;
    if (t >= hist.t0 - 1e-9) hist.samples.push_back(s);
  }
  return hist;
}

}  // namespace indep
