// The evidence of `flight correct` (flight_evidence.hpp).
#include "flight_evidence.hpp"

#include <algorithm>
#include <cmath>
#include <span>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "flight_support.hpp"
#include "probecal/core/file_io.hpp"
#include "probecal/core/signal/spectrum.hpp"

namespace probecal::app {
namespace {

nlohmann::json PairedJson(const bias::PairedStatistics& s) {
  return {{"pairs", s.pairs},
          {"mean_difference", Num(s.mean_difference)},
          {"sd_aircraft", Num(s.sd_aircraft)},
          {"sd_reference", Num(s.sd_reference)},
          {"sd_difference", Num(s.sd_difference)},
          {"correlation", Num(s.correlation)},
          {"band_2sigma", {Num(s.band_low), Num(s.band_high)}}};
}

nlohmann::json ComparisonJson(const bias::ReferenceComparison& c) {
  return {{"speed_mps", PairedJson(c.speed)}, {"direction_deg", PairedJson(c.direction)}};
}

nlohmann::json ProfileJson(const std::vector<bias::ProfileBin>& bins) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& b : bins) {
    out.push_back({{"altitude_m", b.altitude_m},
                   {"samples", b.samples},
                   {"speed_mps", Num(b.speed_mps)},
                   {"speed_sd_mps", Num(b.speed_sd_mps)},
                   {"from_direction_deg", Num(b.from_direction_deg)}});
  }
  return out;
}

std::string Field(double v) {
  if (!std::isfinite(v)) return "";
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

// The Welch spectrum of the horizontal speed, log-binned (20 bins per decade).
Result<signal::Spectrum> SpeedSpectrum(const flight::WindSeries& w, double rate,
                                       std::optional<double> orbit_hz) {
  // The longest stretch without a missing sample (a time shift leaves the edges without probe
  // data).
  std::size_t best_first = 0, best_count = 0;
  for (std::size_t i = 0; i < w.size();) {
    while (i < w.size() && !std::isfinite(w.speed[i])) ++i;
    const std::size_t first = i;
    while (i < w.size() && std::isfinite(w.speed[i])) ++i;
    if (i - first > best_count) best_first = first, best_count = i - first;
  }
  const std::span<const double> speed(w.speed.data() + best_first, best_count);
  signal::WelchOptions o;
  const double seconds = orbit_hz ? 8.0 / *orbit_hz : 82.0;
  o.segment_length = std::min(speed.size(), static_cast<std::size_t>(std::lround(seconds * rate)));
  auto s = signal::WelchPsd(speed, rate, o);
  if (!s) return s;
  return signal::LogBinSpectrum(*s, 20);
}

}  // namespace

nlohmann::json EvidenceJson(const EvidenceInput& in) {
  nlohmann::json j;
  std::vector<std::string> notes;
  if (in.reference != nullptr) {
    auto before = bias::CompareWithReference(*in.before, *in.reference, in.reference_average_s);
    auto after = bias::CompareWithReference(*in.after, *in.reference, in.reference_average_s);
    if (before && after) {
      j["reference"] = {{"average_s", in.reference_average_s},
                        {"before", ComparisonJson(*before)},
                        {"after", ComparisonJson(*after)}};
    } else {
      notes.push_back((before ? after : before).error().message);
    }
  } else {
    notes.emplace_back("no reference comparison: the flight names no sonic file");
  }
  auto pb = bias::AltitudeProfile(*in.before, in.profile_bin_m);
  auto pa = bias::AltitudeProfile(*in.after, in.profile_bin_m);
  if (pb && pa) {
    j["profile"] = {
        {"bin_m", in.profile_bin_m}, {"before", ProfileJson(*pb)}, {"after", ProfileJson(*pa)}};
  } else {
    notes.push_back((pb ? pa : pb).error().message);
  }
  if (in.uncertainty != nullptr) {
    const auto& u = *in.uncertainty;
    j["wind_uncertainty"] = {{"draws", u.draws},
                             {"median_sigma_east_mps", Num(u.median_east)},
                             {"median_sigma_north_mps", Num(u.median_north)},
                             {"median_sigma_up_mps", Num(u.median_up)}};
  }
  if (!notes.empty()) j["evidence_notes"] = notes;
  return j;
}

Status WriteEvidenceFiles(const std::string& dir, const EvidenceInput& in) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    return MakeError(ErrorCode::kIo, dir + ": cannot create the evidence folder: " + ec.message());
  }
  const auto& b = *in.before;
  const auto& a = *in.after;
  const bool sigma = in.uncertainty != nullptr && in.uncertainty->east.size() == a.size();
  std::string series =
      "time_unix_s,altitude_m,yaw_before_deg,yaw_after_deg,speed_before_mps,speed_after_mps,"
      "from_direction_before_deg,from_direction_after_deg,east_before_mps,east_after_mps,"
      "north_before_mps,north_after_mps,up_before_mps,up_after_mps";
  if (sigma) series += ",sigma_east_mps,sigma_north_mps,sigma_up_mps";
  series += '\n';
  for (std::size_t i = 0; i < a.size(); ++i) {
    char t[32];
    std::snprintf(t, sizeof t, "%.3f", a.time_unix_s[i]);
    series += std::string(t) + ',' + Field(a.altitude_m[i]) + ',' + Field(b.yaw_deg[i]) + ',' +
              Field(a.yaw_deg[i]) + ',' + Field(b.speed[i]) + ',' + Field(a.speed[i]) + ',' +
              Field(b.from_direction_deg[i]) + ',' + Field(a.from_direction_deg[i]) + ',' +
              Field(b.eastward[i]) + ',' + Field(a.eastward[i]) + ',' + Field(b.northward[i]) +
              ',' + Field(a.northward[i]) + ',' + Field(b.upward[i]) + ',' + Field(a.upward[i]);
    if (sigma) {
      series += ',' + Field(in.uncertainty->east[i]) + ',' + Field(in.uncertainty->north[i]) + ',' +
                Field(in.uncertainty->up[i]);
    }
    series += '\n';
  }
  auto sb = SpeedSpectrum(b, in.output_rate_hz, in.orbit_frequency_hz);
  auto sa = SpeedSpectrum(a, in.output_rate_hz, in.orbit_frequency_hz);
  if (!sb || !sa) return std::unexpected((sb ? sa : sb).error());
  std::string spectrum = "frequency_hz,speed_psd_before_m2_s,speed_psd_after_m2_s\n";
  for (std::size_t i = 0; i < std::min(sb->size(), sa->size()); ++i) {
    spectrum += Field(sb->frequency_hz[i]) + ',' + Field(sb->density[i]) + ',' +
                Field(sa->density[i]) + '\n';
  }
  auto pb = bias::AltitudeProfile(b, in.profile_bin_m);
  auto pa = bias::AltitudeProfile(a, in.profile_bin_m);
  std::string profile =
      "altitude_m,samples,speed_before_mps,speed_sd_before_mps,from_direction_before_deg,"
      "speed_after_mps,speed_sd_after_mps,from_direction_after_deg\n";
  if (pb && pa) {
    for (const auto& x : *pb) {
      const auto match = std::find_if(pa->begin(), pa->end(),
                                      [&](const auto& p) { return p.altitude_m == x.altitude_m; });
      if (match == pa->end()) continue;
      const auto& y = *match;
      profile += Field(x.altitude_m) + ',' + std::to_string(x.samples) + ',' + Field(x.speed_mps) +
                 ',' + Field(x.speed_sd_mps) + ',' + Field(x.from_direction_deg) + ',' +
                 Field(y.speed_mps) + ',' + Field(y.speed_sd_mps) + ',' +
                 Field(y.from_direction_deg) + '\n';
    }
  }
  const std::pair<const char*, const std::string*> files[] = {
      {"wind_before_after.csv", &series}, {"spectrum.csv", &spectrum}, {"profile.csv", &profile}};
  std::vector<fs::path> written;
  for (const auto& [name, bytes] : files) {
    const fs::path path = fs::path(dir) / name;
    if (auto ok = WriteFileAtomically(path, *bytes); !ok) {
      for (const auto& p : written) fs::remove(p, ec);
      return std::unexpected(ok.error());
    }
    written.push_back(path);
  }
  return {};
}

}  // namespace probecal::app
