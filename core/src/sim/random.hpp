// Deterministic random numbers of the synthetic flight: one stream per purpose (turbulence, each
// sensor's noise) derived from the flight's seed, so changing one sensor leaves the others as they
// were. The normal variates use Box-Muller on our own uniform conversion, so a seed gives the same
// flight with every standard library.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace probecal::sim::detail {

inline std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

class Rng {
 public:
  Rng(std::uint64_t seed, std::uint64_t stream) : engine_(SplitMix64(seed ^ SplitMix64(stream))) {}

  double Uniform() {  // [0, 1)
    return static_cast<double>(engine_() >> 11) * 0x1.0p-53;
  }
  double Normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1 = Uniform();
    while (u1 <= 0.0) u1 = Uniform();
    const double u2 = Uniform();
    const double radius = std::sqrt(-2.0 * std::log(u1));
    spare_ = radius * std::sin(2.0 * std::numbers::pi * u2);
    has_spare_ = true;
    return radius * std::cos(2.0 * std::numbers::pi * u2);
  }
  // sigma * N(0, 1); no draw at all when sigma is 0 keeps noise-free runs cheap.
  double Gauss(double sigma) { return sigma > 0.0 ? sigma * Normal() : 0.0; }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

// Stream identifiers.
enum Stream : std::uint64_t {
  kTurbulenceStream = 1,
  kDaqStream,
  kInsStream,
  kAutopilotStream,
  kPtuStream,
  kSonicStream,
  kGpsLatencyStream,
};

}  // namespace probecal::sim::detail
