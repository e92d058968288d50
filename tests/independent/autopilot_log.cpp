// SPDX-License-Identifier: GPL-3.0-or-later
// autopilot.bin: an ArduPlane 4.0.8-layout DataFlash log (REFERENCE 1) with GPS (5 Hz fixes on
// whole 200 ms GPS epochs, logged after a random latency), ATT (50 Hz), BARO (10 Hz) and ARSP
// (10 Hz reads of an MS4525 sampled at ~100 Hz, each read logging the mean of the samples since
// the previous one).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <vector>

#include "flight.hpp"

namespace indep {
namespace {

int FieldSize(char c) {
  switch (c) {
    case 'b': case 'B': case 'M': return 1;
    case 'h': case 'H': case 'c': case 'C': case 'g': return 2;
    case 'i': case 'I': case 'e': case 'E': case 'L': case 'f': case 'n': return 4;
    case 'q': case 'Q': case 'd': return 8;
    case 'N': return 16;
    case 'Z': case 'a': return 64;
  }
  return 0;
}

class Record {
 public:
  explicit Record(uint8_t id) { b_ = {'\xA3', '\x95', static_cast<char>(id)}; }
  template <typename T>
  Record& Put(T v) {
    char raw[sizeof(T)];
    std::memcpy(raw, &v, sizeof(T));  // little-endian host (x86-64, aarch64)
    b_.append(raw, sizeof(T));
    return *this;
  }
  Record& Chars(const std::string& s, size_t n) {
    std::string t = s.substr(0, n);
    t.resize(n, '\0');
    b_ += t;
    return *this;
  }
  const std::string& Bytes() const { return b_; }

 private:
  std::string b_;
};

struct MsgDef {
  uint8_t id;
  const char *name, *format, *columns, *units, *mults;
};
// Plane 4.0.8 layouts (REFERENCE 1.6); type ids of our choice.
const MsgDef kDefs[] = {
    {128, "FMT", "BBnNZ", "Type,Length,Name,Format,Columns", "-----", "-----"},
    {177, "UNIT", "QbZ", "TimeUS,Id,Label", "s--", "F--"},
    {178, "FMTU", "QBNN", "TimeUS,FmtType,UnitIds,MultIds", "s---", "F---"},
    {179, "MULT", "Qbd", "TimeUS,Id,Mult", "s--", "F--"},
    {129, "PARM", "QNf", "TimeUS,Name,Value", "s--", "F--"},
    {131, "MSG", "QZ", "TimeUS,Message", "s-", "F-"},
    {130, "GPS", "QBIHBcLLeffffB", "TimeUS,Status,GMS,GWk,NSats,HDop,Lat,Lng,Alt,Spd,GCrs,VZ,Yaw,U",
     "s---SmDUmnhnh-", "F---0BGGB000--"},
    {166, "ATT", "QccccCCCC", "TimeUS,DesRoll,Roll,DesPitch,Pitch,DesYaw,Yaw,ErrRP,ErrYaw", "sddddhhdh",
     "FBBBBBBBB"},
    {158, "ARSP", "QffcffBBfB", "TimeUS,Airspeed,DiffPress,Temp,RawPress,Offset,U,Health,Hfp,Pri",
     "snPOPP----", "F00B00----"},
    {135, "BARO", "QffcfIffB", "TimeUS,Alt,Press,Temp,CRt,SMS,Offset,GndTemp,Health", "smPOnsmO-",
     "F00B0C?0-"},
};
const MsgDef& Def(const char* name) {
  for (const auto& d : kDefs)
    if (std::strcmp(d.name, name) == 0) return d;
  return kDefs[0];
}
int Length(const MsgDef& d) {
  int n = 3;
  for (const char* c = d.format; *c; ++c) n += FieldSize(*c);
  return n;
}
int16_t C16(double v) { return static_cast<int16_t>(std::lround(std::clamp(v, -32768.0, 32767.0))); }
uint16_t U16(double v) { return static_cast<uint16_t>(std::lround(std::clamp(v, 0.0, 65535.0))); }

}  // namespace

std::string WriteAutopilotLog(const Flight& f) {
  const Options& o = f.opt;
  const Scenario& sc = f.sc;
  const History& hist = f.hist;
  const double boot0 = f.clk.autopilot, dur = f.Duration();
  const bool noise = o.noise;
  auto us = [&](double t_true) { return static_cast<uint64_t>(std::llround((boot0 + t_true) * 1e6)); };
  std::vector<std::pair<uint64_t, std::string>> recs;  // (TimeUS, bytes), sorted at the end
  const uint64_t t_log = us(0.0);
  std::string out;
  for (const auto& d : kDefs) {
    Record r(128);
    r.Put<uint8_t>(d.id).Put<uint8_t>(static_cast<uint8_t>(Length(d))).Chars(d.name, 4).Chars(d.format, 16).Chars(d.columns, 64);
    out += r.Bytes();
  }
  const std::pair<char, const char*> units[] = {{'-', ""}, {'s', "s"}, {'m', "m"}, {'n', "m/s"}, {'d', "deg"},
                                                {'h', "degheading"}, {'D', "deglatitude"}, {'U', "deglongitude"},
                                                {'P', "Pa"}, {'O', "degC"}, {'S', "satellites"}};
  for (auto [id, label] : units) out += Record(177).Put<uint64_t>(t_log).Put<int8_t>(id).Chars(label, 64).Bytes();
  const std::pair<char, double> mults[] = {{'-', 0}, {'?', 1}, {'0', 1}, {'A', 1e-1}, {'B', 1e-2}, {'C', 1e-3},
                                           {'F', 1e-6}, {'G', 1e-7}};
  for (auto [id, m] : mults) out += Record(179).Put<uint64_t>(t_log).Put<int8_t>(id).Put<double>(m).Bytes();
  for (const auto& d : kDefs)
    if (d.id != 128) out += Record(178).Put<uint64_t>(t_log).Put<uint8_t>(d.id).Chars(d.units, 16).Chars(d.mults, 16).Bytes();
  out += Record(131).Put<uint64_t>(t_log).Chars("ArduPlane V4.0.8 (independent synthetic flight)", 64).Bytes();

  Rng rng(o.seed, 100), jit(o.seed, 101);
  const double rho0 = hist.At(0.0).rho;
  const double ratio = 2.0 / rho0;  // ARSPD_RATIO as an in-flight calibration would leave it
  const double gnd_t = sc.atmo.t_ground - 273.15;
  std::map<std::string, double> parms = {{"ARSPD_RATIO", ratio}, {"ARSPD_TYPE", 1}, {"ARSPD_USE", 1},
                                         {"GPS_TYPE", 1}, {"TRIM_ARSPD_CM", 1800}, {"LOG_BITMASK", 65535}};
  for (const auto& [k, v] : parms) out += Record(129).Put<uint64_t>(t_log).Chars(k, 16).Put<float>(static_cast<float>(v)).Bytes();

  // GPS: fixes on whole 200 ms GPS epochs; TimeUS = boot time of the fix + latency.
  {
    const int64_t start_ns = sc.start_unix_ns;
    const int leap = LeapSeconds(start_ns / 1000000000LL);
    const int64_t gps0 = start_ns - kGpsEpochUnix * 1000000000LL + leap * 1000000000LL;
    const int64_t period = 200000000LL;
    GaussMarkov en(noise ? 0.4 : 0, 30, 0.2, &rng), ee(noise ? 0.4 : 0, 30, 0.2, &rng), ed(noise ? 0.8 : 0, 30, 0.2, &rng);
    double ns = noise ? 1.0 : 0.0;
    for (int64_t g = (gps0 + period - 1) / period * period;; g += period) {
      double t = static_cast<double>(g - gps0) * 1e-9;
      if (t > dur) break;
      Sample s = hist.At(t);
      double lat, lon;
      sc.geo.ToLatLon(s.pn + en.Next(), s.pe + ee.Next(), &lat, &lon);
      double alt = sc.geo.ground_msl - s.pd + ed.Next();
      double vn = s.vn + 0.08 * ns * rng.Gauss(), ve = s.ve + 0.08 * ns * rng.Gauss(), vd = s.vd + 0.12 * ns * rng.Gauss();
      double lat_delay = jit.Uniform(0.0, o.gps_latency_max);
      int64_t week = g / (604800LL * 1000000000LL);
      uint32_t gms = static_cast<uint32_t>((g - week * 604800LL * 1000000000LL) / 1000000LL);
      Record r(Def("GPS").id);
      r.Put<uint64_t>(us(t + lat_delay)).Put<uint8_t>(3).Put<uint32_t>(gms).Put<uint16_t>(static_cast<uint16_t>(week))
          .Put<uint8_t>(static_cast<uint8_t>(13 + (static_cast<int>(t / 37.0) % 3)))
          .Put<int16_t>(C16(100.0 * (0.78 + 0.05 * std::sin(t / 50.0))))
          .Put<int32_t>(static_cast<int32_t>(std::llround(lat * 1e7))).Put<int32_t>(static_cast<int32_t>(std::llround(lon * 1e7)))
          .Put<int32_t>(static_cast<int32_t>(std::llround(alt * 100.0)))
          .Put<float>(static_cast<float>(std::hypot(vn, ve))).Put<float>(static_cast<float>(Wrap360(std::atan2(ve, vn) / kDeg)))
          .Put<float>(static_cast<float>(vd)).Put<float>(0.0f).Put<uint8_t>(1);
      recs.emplace_back(us(t + lat_delay), r.Bytes());
    }
  }
  // ATT at 50 Hz: the autopilot's own AHRS (0.3 deg noise), not the VN-300.
  {
    double na = noise ? 0.3 : 0.0;
    for (long k = 0;; ++k) {
      double t = std::ceil(boot0 / 0.02) * 0.02 - boot0 + 0.02 * k + jit.Uniform(0.0, 3e-4);
      if (t > dur) break;
      Sample s = hist.At(t);
      Record r(Def("ATT").id);
      r.Put<uint64_t>(us(t)).Put<int16_t>(C16(s.roll_cmd / kDeg * 100)).Put<int16_t>(C16((s.roll / kDeg + na * rng.Gauss()) * 100))
          .Put<int16_t>(C16(s.pitch_cmd / kDeg * 100)).Put<int16_t>(C16((s.pitch / kDeg + na * rng.Gauss()) * 100))
          .Put<uint16_t>(U16(Wrap360(s.course_cmd / kDeg) * 100))
          .Put<uint16_t>(U16(std::fmod(Wrap360(s.yaw / kDeg + na * rng.Gauss()) * 100, 36000.0)))
          .Put<uint16_t>(U16(2.0 + 0.5 * std::abs(rng.Gauss()))).Put<uint16_t>(U16(4.0 + std::abs(rng.Gauss())));
      recs.emplace_back(us(t), r.Bytes());
    }
  }
  // BARO at 10 Hz.
  {
    const double p_gnd = sc.atmo.P(0.0);
    GaussMarkov drift(noise ? 4.0 : 0, 120, 0.1, &rng);
    for (long k = 0;; ++k) {
      double t = std::ceil(boot0 / 0.1) * 0.1 - boot0 + 0.1 * k + 0.004 + jit.Uniform(0.0, 5e-4);
      if (t > dur) break;
      Sample s = hist.At(t);
      double p = s.p_baro + drift.Next() + (noise ? 2.0 * rng.Gauss() : 0.0);
      double alt = 44330.77 * (1.0 - std::pow(p / p_gnd, 0.190263));
      Record r(Def("BARO").id);
      r.Put<uint64_t>(us(t)).Put<float>(static_cast<float>(alt)).Put<float>(static_cast<float>(p))
          .Put<int16_t>(C16((s.temp - 273.15 + 9.0) * 100)).Put<float>(static_cast<float>(-s.vd))
          .Put<uint32_t>(static_cast<uint32_t>(std::llround((boot0 + t - 0.004) * 1e3))).Put<float>(0.0f)
          .Put<float>(static_cast<float>(gnd_t)).Put<uint8_t>(1);
      recs.emplace_back(us(t), r.Bytes());
    }
  }
  // ARSP: MS4525 samples (100 Hz, 1.05 Pa counts) through an optional first-order lag (tubing or
  // an old firmware IIR); each 10 Hz read logs the mean of the samples since the previous read.
  {
    std::vector<double> lagged(hist.samples.size());
    double y = hist.samples.front().dp_pitot;
    for (size_t i = 0; i < lagged.size(); ++i) lagged[i] = y = LagStep(y, hist.samples[i].dp_pitot, hist.step, o.reference_lag);
    auto dp_at = [&](double t) {
      double x = std::clamp((t - hist.t0) / hist.step, 0.0, static_cast<double>(lagged.size() - 2));
      size_t i = static_cast<size_t>(x);
      return lagged[i] + (x - static_cast<double>(i)) * (lagged[i + 1] - lagged[i]);
    };
    const double count = 2.0 * 6894.757 / (0.8 * 16383.0);
    const double zero = noise ? 1.3 : 0.0, offset = zero + (noise ? 0.2 : 0.0);
    double next_sample = std::ceil(boot0 / 0.01) * 0.01 - boot0 + 0.0023;
    double sum = 0.0;
    int n = 0;
    for (long k = 1;; ++k) {
      double t_read = std::ceil(boot0 / 0.1) * 0.1 - boot0 + 0.1 * k + 0.007 + jit.Uniform(0.0, 8e-4);
      if (t_read > dur) break;
      while (next_sample <= t_read) {
        double raw = dp_at(next_sample) + zero + (noise ? 0.7 * rng.Gauss() : 0.0);
        sum += count * std::round(raw / count);
        ++n;
        next_sample += 0.01 + jit.Uniform(-4e-4, 4e-4);
      }
      if (n == 0) continue;
      double corrected = sum / n - offset;
      sum = 0.0;
      n = 0;
      Sample s = hist.At(t_read);
      Record r(Def("ARSP").id);
      r.Put<uint64_t>(us(t_read)).Put<float>(static_cast<float>(std::sqrt(std::abs(corrected) * ratio)))
          .Put<float>(static_cast<float>(std::abs(corrected))).Put<int16_t>(C16((s.temp - 273.15 + 3.0) * 100))
          .Put<float>(static_cast<float>(corrected)).Put<float>(static_cast<float>(offset)).Put<uint8_t>(1)
          .Put<uint8_t>(1).Put<float>(1.0f).Put<uint8_t>(1);
      recs.emplace_back(us(t_read), r.Bytes());
    }
  }
  std::stable_sort(recs.begin(), recs.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& r : recs) out += r.second;
  return out;
}

}  // namespace indep
