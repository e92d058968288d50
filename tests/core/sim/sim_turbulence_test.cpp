// The turbulence of the synthetic flight: requested variances and u-w covariance in the
// mean-wind frame, and a -5/3 inertial range in the spectrum the aircraft sees.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <vector>

#include "probecal/core/sim/synthetic_flight.hpp"
#include "probecal/core/sim/wind_field.hpp"
#include "sim_test_helpers.hpp"

namespace probecal::sim {
namespace {

TurbulenceOptions Requested() {
  TurbulenceOptions t;
  t.enabled = true;
  t.sigma_u_mps = 1.2;
  t.sigma_v_mps = 0.9;
  t.sigma_w_mps = 0.7;
  t.uw_covariance_m2_s2 = -0.25;
  t.integral_length_m = 10.0;
  t.min_wavelength_m = 0.25;
  return t;
}

// In-place radix-2 FFT (size a power of two).
void Fft(std::vector<std::complex<double>>& a) {
  const std::size_t n = a.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const std::complex<double> w = std::polar(1.0, -2.0 * M_PI / static_cast<double>(len));
    for (std::size_t i = 0; i < n; i += len) {
      std::complex<double> wk = 1.0;
      for (std::size_t k = 0; k < len / 2; ++k, wk *= w) {
        const auto u = a[i + k], v = a[i + k + len / 2] * wk;
        a[i + k] = u + v;
        a[i + k + len / 2] = u - v;
      }
    }
  }
}

// Welch periodogram (Hann, no overlap): power per frequency bin of `x` sampled at `rate`.
std::vector<double> Periodogram(const std::vector<double>& x, std::size_t seg) {
  std::vector<double> p(seg / 2, 0.0);
  for (std::size_t s = 0; s + seg <= x.size(); s += seg) {
    std::vector<std::complex<double>> a(seg);
    for (std::size_t i = 0; i < seg; ++i) {
      const double w = 0.5 - 0.5 * std::cos(2 * M_PI * static_cast<double>(i) / seg);
      a[i] = w * x[s + i];
    }
    Fft(a);
    for (std::size_t k = 0; k < seg / 2; ++k) p[k] += std::norm(a[k]);
  }
  return p;
}

// Statistics of the truth wind at the tip in the mean-wind frame (u1 downwind, u3 up).
struct Stats {
  double uu = 0, vv = 0, ww = 0, uw = 0;
};

Stats FlightStats(const FlightTruth& t, const WindField& field) {
  const Eigen::Matrix3d frame = field.MeanWindFrame();
  Stats s;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const Eigen::Vector3d w(t.wind_north[i], t.wind_east[i], -t.wind_up[i]);
    const Eigen::Vector3d u = frame.transpose() * (w - field.Mean(t.height_agl_m[i]));
    s.uu += u.x() * u.x();
    s.vv += u.y() * u.y();
    s.ww += u.z() * u.z();
    s.uw += u.x() * u.z();
  }
  const auto n = static_cast<double>(t.size());
  return {s.uu / n, s.vv / n, s.ww / n, s.uw / n};
}

TEST(SimTurbulence, FlightSeesTheRequestedVariancesAndCovariance) {
  FlightSimulationOptions o = testing::QuietOrbit(600.0);
  o.trajectory.kind = TrajectoryKind::kRacetrack;
  o.trajectory.leg_length_m = 1500.0;
  o.wind.turbulence = Requested();
  auto f = SimulateFlight(o);
  ASSERT_TRUE(f) << f.error().ToString();
  auto field = WindField::Create(o.wind, o.seed);
  ASSERT_TRUE(field);
  const Stats s = FlightStats(f->truth, *field);
  EXPECT_NEAR(s.uu, 1.44, 0.144);
  EXPECT_NEAR(s.vv, 0.81, 0.081);
  EXPECT_NEAR(s.ww, 0.49, 0.049);
  EXPECT_LT(s.uw, 0.0);
  EXPECT_NEAR(s.uw, -0.25, 0.06);
  RecordProperty("variances", std::to_string(s.uu) + " " + std::to_string(s.vv) + " " +
                                  std::to_string(s.ww) + " uw " + std::to_string(s.uw));
}

TEST(SimTurbulence, SpaceAverageOfTheFieldIsTheRequestedStressTensor) {
  WindOptions w;
  w.turbulence = Requested();
  w.from_direction_deg = 290.0;
  auto field = WindField::Create(w, 11);
  ASSERT_TRUE(field);
  EXPECT_EQ(field->modes(), 64u * 12u);
  // Many points spread over a box of 100 integral scales (a volume average).
  Stats s;
  const int n = 40000;
  std::uint64_t x = 12345;
  auto next = [&x] {
    x = x * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(x >> 11) * 0x1.0p-53;
  };
  const Eigen::Matrix3d frame = field->MeanWindFrame();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p(1000.0 * next(), 1000.0 * next(), -1000.0 * next());
    const Eigen::Vector3d u = frame.transpose() * field->Turbulence(p, 0.0);
    s.uu += u.x() * u.x() / n;
    s.vv += u.y() * u.y() / n;
    s.ww += u.z() * u.z() / n;
    s.uw += u.x() * u.z() / n;
  }
  EXPECT_NEAR(s.uu, 1.44, 0.07);
  EXPECT_NEAR(s.vv, 0.81, 0.04);
  EXPECT_NEAR(s.ww, 0.49, 0.025);
  EXPECT_NEAR(s.uw, -0.25, 0.03);
  // Frozen and advected: the field at x + U t at time t is the field at x at time 0.
  const Eigen::Vector3d p(10.0, -20.0, -50.0);
  const Eigen::Vector3d moved = field->Turbulence(p + 7.0 * field->advection(), 7.0);
  EXPECT_LT((moved - field->Turbulence(p, 0.0)).norm(), 1e-9);
}

TEST(SimTurbulence, SpectrumHasAMinusFiveThirdsInertialRange) {
  // A 10-minute orbit: the heading sweeps, so every mode spreads over a band of frequencies.
  const double lo = 1.5, hi = 7.0;
  FlightSimulationOptions o = testing::QuietOrbit(600.0);
  o.wind.turbulence = Requested();
  auto f = SimulateFlight(o);
  ASSERT_TRUE(f) << f.error().ToString();
  const FlightTruth& t = f->truth;
  const std::size_t seg = 4096;
  const double rate = 200.0;
  // The spectrum of the turbulent kinetic energy (sum of the three components' spectra).
  std::vector<double> p(seg / 2, 0.0);
  for (const std::vector<double>* comp : {&t.wind_east, &t.wind_north, &t.wind_up}) {
    const std::vector<double> pc = Periodogram(*comp, seg);
    for (std::size_t k = 0; k < p.size(); ++k) p[k] += pc[k];
  }
  {
    // Least-squares slope of log P against log f over lo..hi Hz (1.5..7: k L from 5 to
    // 25, and k below a tenth of the largest wavenumber, where the longitudinal spectrum starts
    // to fall off), on the periodogram averaged in 12 log-spaced bands.
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int m = 0;
    const int bands = 12;
    for (int b = 0; b < bands; ++b) {
      const double f0 = lo * std::pow(hi / lo, static_cast<double>(b) / bands);
      const double f1 = lo * std::pow(hi / lo, static_cast<double>(b + 1) / bands);
      double sum = 0.0;
      int count = 0;
      for (std::size_t k = 1; k < p.size(); ++k) {
        const double freq = static_cast<double>(k) * rate / static_cast<double>(seg);
        if (freq >= f0 && freq < f1) {
          sum += p[k];
          ++count;
        }
      }
      ASSERT_GT(count, 0);
      const double lx = std::log(std::sqrt(f0 * f1)), ly = std::log(sum / count);
      sx += lx;
      sy += ly;
      sxx += lx * lx;
      sxy += lx * ly;
      ++m;
    }
    const double slope = (m * sxy - sx * sy) / (m * sxx - sx * sx);
    EXPECT_NEAR(slope, -5.0 / 3.0, 0.1);
    RecordProperty("tke_spectrum_slope", std::to_string(slope));
  }
}

TEST(SimTurbulence, LaminarByDefault) {
  FlightSimulationOptions o = testing::QuietOrbit(20.0);
  auto f = SimulateFlight(o);
  ASSERT_TRUE(f) << f.error().ToString();
  auto field = WindField::Create(o.wind, o.seed);
  ASSERT_TRUE(field);
  EXPECT_EQ(field->modes(), 0u);
  const Stats s = FlightStats(f->truth, *field);
  EXPECT_LT(s.uu + s.vv + s.ww, 1e-20);
  // The mean wind: 5 m/s from 200 deg blows towards 20 deg: north and east positive.
  EXPECT_NEAR(f->truth.wind_north[0], 5.0 * std::cos(20.0 * testing::kDeg), 1e-12);
  EXPECT_NEAR(f->truth.wind_east[0], 5.0 * std::sin(20.0 * testing::kDeg), 1e-12);
}

}  // namespace
}  // namespace probecal::sim
