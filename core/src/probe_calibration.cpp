#include "probecal/core/probe_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace probecal {

std::string_view OutputName(int output) {
  static constexpr std::string_view kNames[kSurfaceOutputCount] = {"alpha_deg", "beta_deg",
                                                                   "cp_total", "cp_static"};
  return output >= 0 && output < kSurfaceOutputCount ? kNames[output] : "unknown";
}

std::string_view ToString(SurfaceMethod method) {
  switch (method) {
    case SurfaceMethod::kLocal:
      return "local";
    case SurfaceMethod::kAuto:
      return "auto";
    case SurfaceMethod::kPolynomial:
      break;
  }
  return "poly";
}

Result<SurfaceMethod> ParseSurfaceMethod(std::string_view text) {
  if (text == "poly" || text == "polynomial") return SurfaceMethod::kPolynomial;
  if (text == "local") return SurfaceMethod::kLocal;
  if (text == "auto") return SurfaceMethod::kAuto;
  return MakeError(ErrorCode::kInvalidArgument,
                   "unknown method '" + std::string(text) + "' (expected auto, poly or local)");
}

std::string MethodsToText(const OutputMethods& methods) {
  if (std::ranges::count(methods, methods[0]) == kSurfaceOutputCount) {
    return std::string(ToString(methods[0]));
  }
  std::string out;
  for (SurfaceMethod m : methods) out += (out.empty() ? "" : "/") + std::string(ToString(m));
  return out;
}

Result<OutputMethods> ParseMethods(std::string_view text) {
  OutputMethods out{};
  std::vector<std::string_view> parts;
  for (std::size_t at = 0;;) {
    const std::size_t slash = text.find('/', at);
    parts.push_back(text.substr(at, slash == std::string_view::npos ? slash : slash - at));
    if (slash == std::string_view::npos) break;
    at = slash + 1;
  }
  if (parts.size() != 1 && parts.size() != kSurfaceOutputCount) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "method '" + std::string(text) +
                         "': expected poly, local or one per output (alpha/beta/cp_total/"
                         "cp_static)");
  }
  for (int j = 0; j < kSurfaceOutputCount; ++j) {
    auto m = ParseSurfaceMethod(parts[parts.size() == 1 ? 0 : j]);
    if (!m) return std::unexpected(m.error());
    if (*m == SurfaceMethod::kAuto) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "method 'auto' is a fit option; a calibration stores poly or local");
    }
    out[j] = *m;
  }
  return out;
}

std::string_view ToString(SpeedVariable variable) {
  switch (variable) {
    case SpeedVariable::kReynolds:
      return "reynolds";
    case SpeedVariable::kDynamicPressure:
      return "q";
    case SpeedVariable::kMach:
      break;
  }
  return "mach";
}

Result<SpeedVariable> ParseSpeedVariable(std::string_view text) {
  for (SpeedVariable v :
       {SpeedVariable::kMach, SpeedVariable::kReynolds, SpeedVariable::kDynamicPressure}) {
    if (ToString(v) == text) return v;
  }
  return MakeError(ErrorCode::kInvalidArgument, "unknown speed variable '" + std::string(text) +
                                                    "' (expected mach, reynolds or q)");
}

bool SpeedCalibration::UsesPolynomials() const {
  return std::ranges::count(methods, SurfaceMethod::kPolynomial) > 0;
}

bool SpeedCalibration::UsesLocal() const {
  return std::ranges::count(methods, SurfaceMethod::kLocal) > 0;
}

std::string_view SpeedCalibration::MethodLabel() const {
  if (UsesPolynomials() && UsesLocal()) return "mixed";
  return UsesLocal() ? "local" : "poly";
}

std::array<int, kSurfaceOutputCount> SpeedCalibration::Orders() const {
  std::array<int, kSurfaceOutputCount> orders{};
  for (int j = 0; j < kSurfaceOutputCount; ++j) {
    if (methods[j] == SurfaceMethod::kLocal) {
      orders[j] = local ? local->settings()[j].degree : 0;
    } else {
      orders[j] = surfaces[j].order;
    }
  }
  return orders;
}

Status SpeedCalibration::Validate() const {
  for (int j = 0; j < kSurfaceOutputCount; ++j) {
    if (methods[j] != SurfaceMethod::kPolynomial && methods[j] != SurfaceMethod::kLocal) {
      return MakeError(ErrorCode::kInvalidArgument,
                       std::string(OutputName(j)) + ": method must be poly or local");
    }
  }
  if (UsesPolynomials()) {
    for (int j = 0; j < kSurfaceOutputCount; ++j) {
      if (auto ok = surfaces[j].Validate(); !ok) {
        return MakeError(ErrorCode::kInvalidArgument,
                         std::string(OutputName(j)) + ": " + ok.error().message);
      }
    }
  }
  if (UsesLocal() && (!local || local->outputs() != kSurfaceOutputCount)) {
    return MakeError(ErrorCode::kInvalidArgument, "local calibration has no point set");
  }
  const FlowConditions& c = conditions;
  if (!(c.dynamic_pressure_pa > 0.0) || !(c.static_pressure_pa > 0.0) || !(c.temperature_k > 0.0) ||
      !(c.density_kg_m3 > 0.0)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "calibration conditions need positive q, static pressure, temperature and "
                     "density");
  }
  if (!(max_cone_deg >= 0.0 && max_cone_deg < 90.0)) {
    return MakeError(ErrorCode::kInvalidArgument, "calibrated cone angle must lie in [0, 90) deg");
  }
  return {};
}

double ProbeCalibration::SpeedValue(const FlowConditions& c) const {
  switch (speed_variable) {
    case SpeedVariable::kReynolds:
      return c.reynolds;
    case SpeedVariable::kDynamicPressure:
      return c.dynamic_pressure_pa;
    case SpeedVariable::kMach:
      break;
  }
  return c.mach;
}

Status ProbeCalibration::Validate() const {
  if (auto ok = probe.Validate(); !ok) return ok;
  if (speeds.empty()) return MakeError(ErrorCode::kInvalidArgument, "calibration has no speeds");
  if (!(min_denominator_fraction >= 0.0 && min_denominator_fraction < 1.0)) {
    return MakeError(ErrorCode::kInvalidArgument, "min_denominator_fraction must lie in [0, 1)");
  }
  if (!(cone_margin_deg >= 0.0)) {
    return MakeError(ErrorCode::kInvalidArgument, "cone_margin_deg must be >= 0");
  }
  for (std::size_t k = 0; k < speeds.size(); ++k) {
    if (auto ok = speeds[k].Validate(); !ok) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "speed " + std::to_string(k + 1) + ": " + ok.error().message);
    }
    if (speeds.size() > 1) {
      const double s = SpeedValue(speeds[k].conditions);
      if (!std::isfinite(s)) {
        return MakeError(ErrorCode::kInvalidArgument, "speed " + std::to_string(k + 1) +
                                                          " has no " +
                                                          std::string(ToString(speed_variable)) +
                                                          " (Reynolds needs the tip diameter)");
      }
      if (k > 0 && !(s > SpeedValue(speeds[k - 1].conditions))) {
        return MakeError(ErrorCode::kInvalidArgument, "speeds must be distinct and ascending in " +
                                                          std::string(ToString(speed_variable)));
      }
    }
  }
  return {};
}

void ProbeCalibration::SortSpeeds() {
  std::ranges::stable_sort(speeds, {},
                           [this](const SpeedCalibration& s) { return SpeedValue(s.conditions); });
}

}  // namespace probecal
