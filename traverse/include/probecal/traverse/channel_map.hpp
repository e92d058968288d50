// Which scanner channel measures what, and how its raw values become pascals. Roles: the five
// probe holes P1..P5 (instrument hole numbers), the tunnel reference Pitot-static (total, static,
// or a differential q), and the transducers' supply voltage for ratiometric sensors such as the
// TE 4515 of paper 001 (output = supply * (low + (high - low) * (P - Pmin)/(Pmax - Pmin))).
// Pressures come out against the transducers' common reference port (the tunnel static).
#pragma once

#include <array>
#include <optional>
#include <string_view>
#include <vector>

#include "probecal/core/error.hpp"
#include "probecal/traverse/pressure_scanner.hpp"

namespace probecal::traverse {

enum class ChannelRole : int { kP1, kP2, kP3, kP4, kP5, kTotal, kStatic, kDynamic, kSupply };
inline constexpr int kChannelRoleCount = 9;
std::string_view ToString(ChannelRole role);  // "P1".."P5", "total", "static", "q", "supply"
Result<ChannelRole> ParseChannelRole(std::string_view text);

struct ChannelConversion {
  enum class Kind { kIdentity, kLinear, kRatiometric };
  Kind kind = Kind::kIdentity;
  // Linear: Pa = gain * (x - offset).
  double gain = 1.0;
  double offset = 0.0;
  // Ratiometric: x / supply = low + (high - low) * (P - p_min) / (p_max - p_min).
  double p_min_pa = -500.0;
  double p_max_pa = 500.0;
  double low_fraction = 0.1;
  double high_fraction = 0.9;
  double nominal_supply = 5.0;  // volts, when no supply channel is mapped

  [[nodiscard]] Status Validate() const;
  [[nodiscard]] double ToPascal(double x, double supply) const;
  // Inverse of ToPascal (what the sensor outputs for pressure p): used by the simulator.
  [[nodiscard]] double FromPascal(double p, double supply) const;
  // Outside the sensor's output band (ratiometric) or beyond |p| range limits.
  [[nodiscard]] bool Saturated(double x, double supply) const;
};

// Per frame, SI: hole pressures by hole number against the common reference, the tunnel's
// total, static and dynamic pressure (q is always filled: measured, or total - static).
struct RigSamples {
  std::array<std::vector<double>, 5> hole_pa;
  std::vector<double> total_pa, static_pa, dynamic_pa;
  std::vector<double> device_time_s;
  std::vector<std::uint64_t> frame_index;
  std::uint32_t flags = 0;  // BlockFlag, plus kBlockSaturated from the conversions
  std::uint64_t missing_frames = 0;

  [[nodiscard]] std::size_t size() const { return dynamic_pa.size(); }
};

struct ChannelMap {
  std::array<std::optional<int>, kChannelRoleCount> channel;  // device channel numbers
  std::array<ChannelConversion, kChannelRoleCount> conversion;

  // P1..P5 required; q from a dynamic channel or from total (and static, else 0).
  [[nodiscard]] Status Validate() const;
  // The device channels to scan, ascending (the order of PressureBlock columns).
  [[nodiscard]] std::vector<int> ScanChannels() const;
  // `block` must come from a scan configured with ScanChannels().
  [[nodiscard]] Result<RigSamples> Convert(const PressureBlock& block) const;
};

}  // namespace probecal::traverse
