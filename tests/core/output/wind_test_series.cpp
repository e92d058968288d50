#include "wind_test_series.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

namespace probecal::output::testing {

namespace fs = std::filesystem;

flight::WindSeries SyntheticWindSeries(std::size_t n, unsigned seed) {
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  constexpr double kPi = 3.14159265358979323846;
  std::mt19937 rng(seed);
  std::normal_distribution<double> gust(0.0, 0.4);
  flight::WindSeries s;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 0.1 * static_cast<double>(i);
    const double orbit = 2.0 * kPi * t / 28.0;
    s.time_unix_s.push_back(1679885884.0 + t);
    s.lat_deg.push_back(46.812244 + 0.0009 * std::sin(orbit));
    s.lon_deg.push_back(6.944007 + 0.0013 * std::cos(orbit));
    s.altitude_m.push_back(494.26 + 0.5 * t);
    const double u = 3.5355 + gust(rng);
    const double v = 3.5355 + gust(rng);
    s.eastward.push_back(u);
    s.northward.push_back(v);
    s.upward.push_back(0.3 * gust(rng));
    s.speed.push_back(std::hypot(u, v));
    s.from_direction_deg.push_back(std::fmod(std::atan2(-u, -v) * 180.0 / kPi + 360.0, 360.0));
    const bool no_ptu = i % 7 == 3;
    s.air_temperature_k.push_back(no_ptu ? kNan : 278.321 - 0.0065 * 0.5 * t);
    s.relative_humidity_pct.push_back(no_ptu || i % 5 == 2 ? kNan : 50.0 + 0.01 * t);
    s.air_pressure_pa.push_back(no_ptu ? kNan : 95612.67 - 0.5 * t * 11.6);
    const bool no_angles = i % 11 == 5;
    s.roll_deg.push_back(no_angles ? kNan : 25.0 + gust(rng));
    s.pitch_deg.push_back(no_angles ? kNan : 3.0 + gust(rng));
    s.yaw_deg.push_back(std::fmod(orbit * 180.0 / kPi + 90.0, 360.0));
    s.airspeed_mps.push_back(no_angles ? kNan : 18.0 + gust(rng));
    s.alpha_deg.push_back(no_angles ? kNan : 4.0 + gust(rng));
    s.beta_deg.push_back(no_angles ? kNan : gust(rng));
    s.flags.push_back(no_angles ? 8U : static_cast<std::uint32_t>(i % 8));
  }
  return s;
}

flight::WindProvenance SyntheticProvenance() {
  flight::WindProvenance p;
  p.probe_name = "Kirk";
  p.calibration_version = "3";
  p.calibration_source = "database:/tmp/lab.db";
  p.corrections_applied = {"time alignment", "bias correction"};
  p.software_version = "probecal 0.1.0";
  p.flight_id = "F0042";
  p.platform_name = "00001";
  p.history = "probecal flight --config flight.json -o out.nc";
  return p;
}

bool SameColumn(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::isnan(a[i]) != std::isnan(b[i])) return false;
    if (!std::isnan(a[i]) && a[i] != b[i]) return false;
  }
  return true;
}

ScratchDir::ScratchDir() {
  std::random_device rd;
  const auto tag = std::to_string(rd()) + "_" +
                   std::to_string(std::chrono::steady_clock::now().time_since_epoch().count());
  path_ = fs::temp_directory_path() / ("probecal_output_test_" + tag);
  fs::create_directories(path_);
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

int ScratchDir::EntryCount() const {
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(path_)) ++n;
  return n;
}

std::optional<std::string> Ncdump(const std::string& args, const fs::path& file) {
  if (std::system("command -v ncdump >/dev/null 2>&1") != 0) return std::nullopt;
  const std::string command = "ncdump " + args + " '" + file.string() + "' 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return std::nullopt;
  std::string out;
  char buffer[4096];
  std::size_t got = 0;
  while ((got = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) out.append(buffer, got);
  ::pclose(pipe);
  return out;
}

}  // namespace probecal::output::testing
