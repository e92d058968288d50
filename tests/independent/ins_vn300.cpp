// SPDX-License-Identifier: GPL-3.0-or-later
// ins.vn300: VN-300 binary output packets at 200 Hz (REFERENCE 2.1-2.3, 2.6), Common group with
// TimeStartup, TimeGps (optional), YawPitchRoll, AngularRate, Position, Velocity, InsStatus; and
// truth.csv, one row per INS sample (format of probecal's truth_csv.hpp, version 1).
#include <cmath>
#include <cstring>

#include "flight.hpp"

namespace indep {
namespace {

uint16_t Crc16(const std::string& b, size_t from) {
  uint16_t crc = 0;
  for (size_t i = from; i < b.size(); ++i) {
    crc = static_cast<uint16_t>((crc >> 8) | (crc << 8));
    crc ^= static_cast<uint8_t>(b[i]);
    crc ^= static_cast<uint16_t>((crc & 0xFF) >> 4);
    crc ^= static_cast<uint16_t>(crc << 12);
    crc ^= static_cast<uint16_t>((crc & 0x00FF) << 5);
  }
  return crc;
}
template <typename T>
void Put(std::string* b, T v) {
  char raw[sizeof(T)];
  std::memcpy(raw, &v, sizeof(T));  // little-endian host
  b->append(raw, sizeof(T));
}

}  // namespace

void WriteInsAndTruth(const Flight& f, std::string* ins, std::string* truth) {
  const Scenario& sc = f.sc;
  const Biases& bias = f.bias;
  const bool noise = f.opt.noise, gps_time = f.opt.ins_gps_time;
  Rng rng(f.opt.seed, 200);
  const double dt = 0.005;
  const double n = noise ? 1.0 : 0.0;
  // Errors: white noise plus slow Gauss-Markov wander (aided-INS behaviour).
  GaussMarkov wr(0.03 * n, 60, dt, &rng), wp(0.03 * n, 60, dt, &rng), wy(0.15 * n, 200, dt, &rng);
  GaussMarkov wvn(0.015 * n, 20, dt, &rng), wve(0.015 * n, 20, dt, &rng), wvd(0.01 * n, 20, dt, &rng);
  GaussMarkov wpn(0.3 * n, 60, dt, &rng), wpe(0.3 * n, 60, dt, &rng), wpd(0.5 * n, 60, dt, &rng);
  const int64_t start_ns = sc.start_unix_ns;
  const int leap = LeapSeconds(start_ns / 1000000000LL);
  const int64_t ins0_ns = static_cast<int64_t>(std::llround(f.clk.ins * 1e9));
  const int64_t period_ns = 5000000;
  const uint16_t mask = static_cast<uint16_t>((1u << 0) | (gps_time ? 1u << 1 : 0u) | (1u << 3) | (1u << 5) |
                                              (1u << 6) | (1u << 7) | (1u << 12));

  truth->clear();
  auto line = [&](const std::string& s) { *truth += s + "\n"; };
  line("# probecal synthetic flight truth, version 1");
  const double start = f.StartUnix();
  auto clock = [&](const char* name, double reading, double drift) {
    line(std::string("# clock,") + name + "," + Shortest(reading) + "," + Shortest(reading - start) + "," + Shortest(drift));
  };
  clock("probe_daq", f.clk.daq, f.clk.daq_drift_ppm);
  clock("ins", f.clk.ins, 0.0);
  clock("autopilot", f.clk.autopilot, 0.0);
  clock("ptu", start, 0.0);
  line("# biases," + Shortest(bias.dtheta_deg) + "," + Shortest(bias.dphi_deg) + "," + Shortest(bias.dgamma_deg) + "," +
       Shortest(bias.zeta) + "," + Shortest(bias.dt_s));
  line("# lever_arm_m," + Shortest(kProbeLever.x()) + "," + Shortest(kProbeLever.y()) + "," + Shortest(kProbeLever.z()));
  line("# probe_mounting_deg,0,0,0");
  line("time_unix_s,lat_deg,lon_deg,alt_msl_m,height_agl_m,wind_east,wind_north,wind_up,roll_deg,pitch_deg,yaw_deg,"
       "p_rad_s,q_rad_s,r_rad_s,vn,ve,vd,alpha_deg,beta_deg,airspeed_mps,dynamic_pressure_pa,static_pressure_pa,"
       "temperature_k,relative_humidity_pct");

  ins->clear();
  int64_t dur_ns = static_cast<int64_t>(std::llround(f.Duration() * 1e9));
  for (int64_t c = (ins0_ns + period_ns - 1) / period_ns * period_ns;; c += period_ns) {
    int64_t t_ns = c - ins0_ns;
    if (t_ns > dur_ns) break;
    double t = static_cast<double>(t_ns) * 1e-9;
    Sample s = f.hist.At(t);
    // --- VN-300 packet ---
    std::string b;
    b.push_back(static_cast<char>(0xFA));
    b.push_back(0x01);
    Put<uint16_t>(&b, mask);
    Put<uint64_t>(&b, static_cast<uint64_t>(c));
    if (gps_time) {
      int64_t gps_ns = start_ns + t_ns - kGpsEpochUnix * 1000000000LL + leap * 1000000000LL;
      Put<uint64_t>(&b, static_cast<uint64_t>(gps_ns));
    }
    double yaw = Wrap180(s.yaw / kDeg - bias.dgamma_deg + wy.Next() + 0.05 * n * rng.Gauss());
    double pitch = s.pitch / kDeg - bias.dtheta_deg + wp.Next() + 0.01 * n * rng.Gauss();
    double roll = Wrap180(s.roll / kDeg - bias.dphi_deg + wr.Next() + 0.01 * n * rng.Gauss());
    Put<float>(&b, static_cast<float>(yaw));
    Put<float>(&b, static_cast<float>(pitch));
    Put<float>(&b, static_cast<float>(roll));
    Put<float>(&b, static_cast<float>(s.p + 0.002 * n * rng.Gauss()));
    Put<float>(&b, static_cast<float>(s.q + 0.002 * n * rng.Gauss()));
    Put<float>(&b, static_cast<float>(s.r + 0.002 * n * rng.Gauss()));
    double lat, lon;
    sc.geo.ToLatLon(s.pn + wpn.Next(), s.pe + wpe.Next(), &lat, &lon);
    double alt_msl = sc.geo.ground_msl - s.pd;
    Put<double>(&b, lat);
    Put<double>(&b, lon);
    Put<double>(&b, alt_msl + sc.geo.geoid_n + wpd.Next());  // WGS-84 ellipsoidal height
    Put<float>(&b, static_cast<float>(s.vn + wvn.Next() + 0.01 * n * rng.Gauss()));
    Put<float>(&b, static_cast<float>(s.ve + wve.Next() + 0.01 * n * rng.Gauss()));
    Put<float>(&b, static_cast<float>(s.vd + wvd.Next() + 0.01 * n * rng.Gauss()));
    // Mode 2 (tracking), GNSS fix OK, GNSS compass bit; bit 7 toggles (reserved).
    uint16_t status = 0x0002 | 0x0004 | 0x0100 | (((c / 1000000000LL) & 1) ? 0x0080 : 0);
    Put<uint16_t>(&b, status);
    uint16_t crc = Crc16(b, 1);
    b.push_back(static_cast<char>(crc >> 8));
    b.push_back(static_cast<char>(crc & 0xFF));
    *ins += b;
    // --- truth row ---
    double tlat, tlon;
    sc.geo.ToLatLon(s.pn, s.pe, &tlat, &tlon);
    const double vals[] = {tlat, tlon, alt_msl, -s.pd, s.we, s.wn, -s.wd, s.roll / kDeg, s.pitch / kDeg,
                           Wrap360(s.yaw / kDeg), s.p, s.q, s.r, s.vn, s.ve, s.vd, s.alpha / kDeg, s.beta / kDeg,
                           s.tas, s.qdyn, s.ps_tip, s.temp, s.rh};
    std::string row = Shortest(start + t);
    for (double v : vals) row += "," + Shortest(v);
    line(row);
  }
}

}  // namespace indep
