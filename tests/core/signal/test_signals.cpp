#include "test_signals.hpp"

#include <fftw3.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <numbers>
#include <random>

namespace probecal::signal::testing {

std::vector<double> SpectralNoise(std::size_t n, double fs,
                                  const std::function<double(double)>& amplitude, unsigned seed,
                                  double delay_s) {
  const std::size_t bins = n / 2 + 1;
  std::vector<std::complex<double>> spectrum(bins);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (std::size_t k = 1; k < bins; ++k) {
    const double f = static_cast<double>(k) * fs / static_cast<double>(n);
    const double re = normal(rng),
                 im = normal(rng);  // drawn for every bin: same seed, same process
    const double phase = -2.0 * std::numbers::pi * f * delay_s;
    spectrum[k] = amplitude(f) * std::complex<double>(re, im) * std::polar(1.0, phase);
  }
  if (n % 2 == 0) spectrum[bins - 1] = {spectrum[bins - 1].real(), 0.0};
  std::vector<double> x(n);
  fftw_plan plan =
      fftw_plan_dft_c2r_1d(static_cast<int>(n), reinterpret_cast<fftw_complex*>(spectrum.data()),
                           x.data(), FFTW_ESTIMATE);
  fftw_execute(plan);
  fftw_destroy_plan(plan);
  double mean = 0.0, ss = 0.0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(n);
  for (double v : x) ss += (v - mean) * (v - mean);
  const double scale = 1.0 / std::sqrt(ss / static_cast<double>(n));
  for (double& v : x) v = (v - mean) * scale;
  return x;
}

std::vector<double> WhiteNoise(std::size_t n, double sigma, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, sigma);
  std::vector<double> x(n);
  for (double& v : x) v = normal(rng);
  return x;
}

double SineAmplitude(std::span<const double> t, std::span<const double> y, double f) {
  Eigen::MatrixXd a(static_cast<Eigen::Index>(t.size()), 3);
  Eigen::VectorXd b(static_cast<Eigen::Index>(t.size()));
  for (std::size_t i = 0; i < t.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    a(r, 0) = std::sin(2.0 * std::numbers::pi * f * t[i]);
    a(r, 1) = std::cos(2.0 * std::numbers::pi * f * t[i]);
    a(r, 2) = 1.0;
    b(r) = y[i];
  }
  const Eigen::Vector3d c = a.colPivHouseholderQr().solve(b);
  return std::hypot(c(0), c(1));
}

std::vector<double> Times(std::size_t n, double t0, double dt) {
  std::vector<double> t(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = t0 + static_cast<double>(i) * dt;
  return t;
}

}  // namespace probecal::signal::testing
