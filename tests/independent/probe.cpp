// SPDX-License-Identifier: GPL-3.0-or-later
#include "probe.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace indep {

namespace {
constexpr double kStagnationDrop = 1.85;  // Cp = 1 - k sin^2(psi); potential flow has 9/4
constexpr double kSeparatedCp = -0.50;    // floor of the separated leeward side
constexpr double kFloorSmoothing = 0.15;
}  // namespace

ProbeModel::ProbeModel() {
  // Hole half-angles (deg) with manufacturing scatter: right, left, down, up.
  const double d2 = 42.6 * kDeg, d3 = 41.5 * kDeg, d4 = 42.3 * kDeg, d5 = 41.7 * kDeg;
  std::array<Vec3, 5> n{Vec3(1, 0, 0), Vec3(std::cos(d2), std::sin(d2), 0),
                        Vec3(std::cos(d3), -std::sin(d3), 0), Vec3(std::cos(d4), 0, std::sin(d4)),
                        Vec3(std::cos(d5), 0, -std::sin(d5))};
  // The hole pattern is clocked 0.4 deg about the axis and the tip is bent 0.3 deg nose-down,
  // 0.15 deg to starboard relative to the shank (the axis the calibration angles refer to).
  Mat3 r = (Eigen::AngleAxisd(0.15 * kDeg, Vec3::UnitZ()) * Eigen::AngleAxisd(-0.3 * kDeg, Vec3::UnitY()) *
            Eigen::AngleAxisd(0.4 * kDeg, Vec3::UnitX()))
               .toRotationMatrix();
  for (int i = 0; i < 5; ++i) normal_[i] = (r * n[i]).normalized();
}

double ProbeModel::HoleCp(double psi) const {
  double s = std::sin(psi);
  double pot = 1.0 - kStagnationDrop * s * s;
  double d = pot - kSeparatedCp;
  // Smooth maximum of the attached-flow value and the separated floor.
  return 0.5 * (pot + kSeparatedCp + std::sqrt(d * d + kFloorSmoothing * kFloorSmoothing));
}

std::array<double, 5> ProbeModel::Cp(const Vec3& e) const {
  std::array<double, 5> cp{};
  for (int i = 0; i < 5; ++i) cp[i] = HoleCp(std::acos(std::clamp(normal_[i].dot(e), -1.0, 1.0)));
  // The centre hole has a finite diameter: it averages over a small cone, reading slightly low.
  cp[0] -= 0.004;
  return cp;
}

double ProbeModel::CpShankStatic(const Vec3& e) const {
  double sin2 = 1.0 - e.x() * e.x();
  return -0.015 - 0.55 * sin2;
}

std::string ProbeModel::WritePcf(uint64_t seed, int64_t cal_unix_s, bool noise) const {
  Rng rng(seed, 41);
  struct Point { double theta, phi; };
  std::vector<Point> cal, tst;
  // Calibration grid: 18 cone rings 0 ... 30 deg, points per ring ~6.2 per ring index (as the
  // factory grids), roll from -180 to 180.
  const int rings = 17;
  for (int k = 0; k <= rings; ++k) {
    double theta = 30.0 * k / rings;
    int n = k == 0 ? 1 : static_cast<int>(std::lround(6.15 * k + 0.85));
    for (int j = 0; j < n; ++j) cal.push_back({theta, -180.0 + 360.0 * (j + 0.5) / n});
  }
  // Independent test points, off the grid (rings at 4, 8, ..., 20 deg and one near 0).
  tst.push_back({0.141, 45.0});
  const int counts[] = {7, 13, 18, 25, 31};
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < counts[k]; ++j) tst.push_back({4.0 * (k + 1), 180.0 - 360.0 * (j + 0.3) / counts[k]});

  Civil c = CivilFromUnix(cal_unix_s);
  std::string out;
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "FileType=PCF\nNHL=14\nDate=%02u/%02u/%02d\t%02u:%02u:%02u\nFacility=IND\n"
                "Serial=IND-%llu\nCustomer=probecal independent generator\nNP=6\nMach=0.050000\n"
                "Calibration=1:1\nCalPts=%zu\nTstPts=%zu\nPortNumbering=AP Standard\n"
                "Units=Torr C m/s kg/m^3 deg mm \n",
                c.month, c.day, c.year % 100, c.hour, c.minute, c.second,
                static_cast<unsigned long long>(seed), cal.size(), tst.size());
  out += buf;
  out += "Theta[deg]\tPhi[deg]\tP1[Torr]\tP2[Torr]\tP3[Torr]\tP4[Torr]\tP5[Torr]\tP6[Torr]\tPt[Torr]\tPs[Abs,Torr]\tTs[C]\t\n";
  const double ps_torr = 704.8, ts_c = 24.3;
  auto row = [&](Point pt) {
    double theta = pt.theta + (noise && pt.theta > 0 ? rng.Uniform(-0.01, 0.01) : 0.0);
    double phi = pt.phi + (noise && pt.theta > 0 ? rng.Uniform(-0.02, 0.02) : 0.0);
    double mach = 0.05 * (1.0 + (noise ? 0.003 * rng.Gauss() : 0.0));
    double ps = ps_torr + (noise ? 0.15 * rng.Gauss() : 0.0);
    double qc = ps * (std::pow(1.0 + 0.2 * mach * mach, 3.5) - 1.0);  // Torr
    double th = theta * kDeg, ph = phi * kDeg;
    Vec3 e(std::cos(th), std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph));
    auto cp = Cp(e);
    double p[7];
    for (int i = 0; i < 5; ++i) p[i] = cp[i] * qc;
    p[5] = CpShankStatic(e) * qc;
    p[6] = qc;
    for (double& v : p)
      if (noise) v += 0.0004 * rng.Gauss();
    std::snprintf(buf, sizeof buf, "%7.3f\t%7.3f\t%9.5f\t%9.5f\t%9.5f\t%9.5f\t%9.5f\t%9.5f\t%9.5f\t%9.5f\t%6.2f\t\n",
                  theta, phi, p[0], p[1], p[2], p[3], p[4], p[5], p[6], ps, ts_c);
    out += buf;
  };
  for (auto pt : cal) row(pt);
  for (auto pt : tst) row(pt);
  return out;
}

}  // namespace indep
