#include "probecal/traverse/channel_map.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace probecal::traverse {
namespace {

constexpr std::string_view kRoleNames[kChannelRoleCount] = {"P1",    "P2",     "P3", "P4",    "P5",
                                                            "total", "static", "q",  "supply"};

}  // namespace

std::string_view ToString(ChannelRole role) { return kRoleNames[static_cast<int>(role)]; }

Result<ChannelRole> ParseChannelRole(std::string_view text) {
  for (int r = 0; r < kChannelRoleCount; ++r) {
    if (kRoleNames[r] == text) return static_cast<ChannelRole>(r);
  }
  return MakeError(ErrorCode::kInvalidArgument, "unknown channel role '" + std::string(text) +
                                                    "' (P1..P5, total, static, q, supply)");
}

Status ChannelConversion::Validate() const {
  switch (kind) {
    case Kind::kIdentity:
      return {};
    case Kind::kLinear:
      if (!(std::isfinite(gain) && gain != 0.0 && std::isfinite(offset))) {
        return MakeError(ErrorCode::kInvalidArgument, "linear conversion needs a finite gain != 0");
      }
      return {};
    case Kind::kRatiometric:
      if (!(p_max_pa > p_min_pa) || !(high_fraction > low_fraction) || !(low_fraction >= 0.0) ||
          !(high_fraction <= 1.0) || !(nominal_supply > 0.0)) {
        return MakeError(ErrorCode::kInvalidArgument,
                         "ratiometric conversion needs p_max > p_min, 0 <= low < high <= 1 and a "
                         "positive supply");
      }
      return {};
  }
  return {};
}

double ChannelConversion::ToPascal(double x, double supply) const {
  switch (kind) {
    case Kind::kIdentity:
      return x;
    case Kind::kLinear:
      return gain * (x - offset);
    case Kind::kRatiometric: {
      const double fraction = x / supply;
      return p_min_pa +
             (fraction - low_fraction) / (high_fraction - low_fraction) * (p_max_pa - p_min_pa);
    }
  }
  return x;
}

double ChannelConversion::FromPascal(double p, double supply) const {
  switch (kind) {
    case Kind::kIdentity:
      return p;
    case Kind::kLinear:
      return p / gain + offset;
    case Kind::kRatiometric: {
      const double f =
          low_fraction + (high_fraction - low_fraction) * (p - p_min_pa) / (p_max_pa - p_min_pa);
      return std::clamp(f, 0.0, 1.0) * supply;  // a real output cannot leave the rails
    }
  }
  return p;
}

bool ChannelConversion::Saturated(double x, double supply) const {
  if (kind != Kind::kRatiometric) return !std::isfinite(x);
  const double f = x / supply;
  return !(f > low_fraction * 0.5 && f < 1.0 - (1.0 - high_fraction) * 0.5);
}

Status ChannelMap::Validate() const {
  for (int r = 0; r < 5; ++r) {
    if (!channel[r]) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "channel map: no channel for " + std::string(kRoleNames[r]));
    }
  }
  const int dyn = static_cast<int>(ChannelRole::kDynamic);
  const int tot = static_cast<int>(ChannelRole::kTotal);
  if (!channel[dyn] && !channel[tot]) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "channel map: the tunnel reference needs a q or a total channel");
  }
  std::vector<int> used;
  for (int r = 0; r < kChannelRoleCount; ++r) {
    if (!channel[r]) continue;
    if (*channel[r] < 0) {
      return MakeError(ErrorCode::kInvalidArgument, "channel map: negative channel number");
    }
    if (auto ok = conversion[r].Validate(); !ok) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "channel map: " + std::string(kRoleNames[r]) + ": " + ok.error().message);
    }
    used.push_back(*channel[r]);
  }
  std::ranges::sort(used);
  if (std::ranges::adjacent_find(used) != used.end()) {
    return MakeError(ErrorCode::kInvalidArgument, "channel map: two roles share one channel");
  }
  return {};
}

std::vector<int> ChannelMap::ScanChannels() const {
  std::vector<int> out;
  for (const auto& c : channel) {
    if (c) out.push_back(*c);
  }
  std::ranges::sort(out);
  return out;
}

Result<RigSamples> ChannelMap::Convert(const PressureBlock& block) const {
  const std::vector<int> scan = ScanChannels();
  if (block.channels != scan.size()) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "channel map: block has " + std::to_string(block.channels) +
                         " channels, the map scans " + std::to_string(scan.size()));
  }
  auto column = [&](int role) {
    const auto it = std::ranges::find(scan, *channel[role]);
    return static_cast<std::size_t>(it - scan.begin());
  };
  RigSamples s;
  s.flags = block.flags;
  s.missing_frames = block.missing_frames;
  s.device_time_s = block.device_time_s;
  s.frame_index = block.frame_index;
  const int supply_role = static_cast<int>(ChannelRole::kSupply);
  for (std::size_t f = 0; f < block.frames; ++f) {
    double value[kChannelRoleCount];
    const double supply = channel[supply_role] ? block.At(f, column(supply_role))
                                               : conversion[supply_role].nominal_supply;
    for (int r = 0; r < kChannelRoleCount; ++r) {
      if (!channel[r]) {
        value[r] = NAN;
        continue;
      }
      const double x = block.At(f, column(r));
      const ChannelConversion& conv = conversion[r];
      const double s_for = channel[supply_role] ? supply : conv.nominal_supply;
      if (r != supply_role && conv.Saturated(x, s_for)) s.flags |= kBlockSaturated;
      value[r] = r == supply_role ? x : conv.ToPascal(x, s_for);
    }
    for (int h = 0; h < 5; ++h) s.hole_pa[h].push_back(value[h]);
    const double total = value[static_cast<int>(ChannelRole::kTotal)];
    const double stat = channel[static_cast<int>(ChannelRole::kStatic)]
                            ? value[static_cast<int>(ChannelRole::kStatic)]
                            : 0.0;
    s.total_pa.push_back(total);
    s.static_pa.push_back(stat);
    s.dynamic_pa.push_back(channel[static_cast<int>(ChannelRole::kDynamic)]
                               ? value[static_cast<int>(ChannelRole::kDynamic)]
                               : total - stat);
  }
  return s;
}

}  // namespace probecal::traverse
