// A probe calibration as the flight pipeline uses it: for each calibrated speed, four surfaces
// over (Cp_yaw, Cp_pitch) giving alpha, beta, Cp_total and Cp_static, plus the flow conditions of
// that speed. Several speeds of one probe form one calibration; apply interpolates between them
// (apply_calibration.hpp). This is a value type; files are read and written in
// probecal::calibration.
#pragma once

#include <array>
#include <limits>
#include <memory>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "probecal/core/coefficients.hpp"
#include "probecal/core/error.hpp"
#include "probecal/core/local_surface.hpp"
#include "probecal/core/polynomial_surface.hpp"
#include "probecal/core/probe.hpp"

namespace probecal {

// Outputs of the surface fits, in this order everywhere (columns, arrays, files).
enum class SurfaceOutput : int { kAlpha = 0, kBeta = 1, kCpTotal = 2, kCpStatic = 3 };
inline constexpr int kSurfaceOutputCount = 4;
std::string_view OutputName(int output);  // alpha_deg, beta_deg, cp_total, cp_static

// kAuto is a fit option only (issue 21): each output gets the method that cross-validates better.
enum class SurfaceMethod { kPolynomial, kLocal, kAuto };
std::string_view ToString(SurfaceMethod method);  // "poly" | "local" | "auto"
Result<SurfaceMethod> ParseSurfaceMethod(std::string_view text);

using OutputMethods = std::array<SurfaceMethod, kSurfaceOutputCount>;
// "poly" or "local" when every output has it, else one per output joined by '/' in output order
// ("local/local/poly/local"): the method field of the CSV and MATLAB exports.
std::string MethodsToText(const OutputMethods& methods);
Result<OutputMethods> ParseMethods(std::string_view text);  // the inverse; poly or local only

// Which quantity multi-speed calibrations are interpolated in.
enum class SpeedVariable { kMach, kReynolds, kDynamicPressure };
std::string_view ToString(SpeedVariable variable);  // "mach" | "reynolds" | "q"
Result<SpeedVariable> ParseSpeedVariable(std::string_view text);

inline constexpr double kNotAvailable = std::numeric_limits<double>::quiet_NaN();

// Free-stream conditions of one calibrated speed (means over its fit points).
struct FlowConditions {
  double mach = kNotAvailable;
  double mach_nominal = kNotAvailable;  // as the file or sweep plan states it
  double dynamic_pressure_pa = kNotAvailable;
  double static_pressure_pa = kNotAvailable;  // absolute
  double temperature_k = kNotAvailable;
  double relative_humidity_pct = 0.0;
  double density_kg_m3 = kNotAvailable;
  double speed_m_s = kNotAvailable;
  double reynolds = kNotAvailable;  // on the tip diameter; NaN when it is unknown
};

struct SpeedCalibration {
  FlowConditions conditions;
  // The surface each output is evaluated from. When any output is kPolynomial all four
  // `surfaces` are stored; when any is kLocal, `local` holds all four outputs (a "mixed" speed
  // has both, as `fit --method auto` makes it).
  OutputMethods methods{SurfaceMethod::kPolynomial, SurfaceMethod::kPolynomial,
                        SurfaceMethod::kPolynomial, SurfaceMethod::kPolynomial};
  std::array<PolynomialSurface, kSurfaceOutputCount> surfaces;
  std::shared_ptr<const LocalSurface> local;
  double max_cone_deg = 0.0;  // widest cone angle among the fit points
  int n_fit = 0;
  // Cross-validation RMSE per candidate order (rows from cv_min_order) and output; may be empty.
  Eigen::MatrixXd cv_rmse;
  int cv_min_order = 1;

  void SetMethod(SurfaceMethod method) { methods.fill(method); }
  [[nodiscard]] bool UsesPolynomials() const;
  [[nodiscard]] bool UsesLocal() const;
  // "poly", "local" or "mixed".
  [[nodiscard]] std::string_view MethodLabel() const;
  // Orders (poly outputs) or local degrees (local outputs), per output.
  [[nodiscard]] std::array<int, kSurfaceOutputCount> Orders() const;
  [[nodiscard]] Status Validate() const;
};

struct ProbeCalibration {
  ProbeDescription probe;
  CoefficientDefinition coefficients = CoefficientDefinition::kTreasterYocum;
  // A sample is flagged when its coefficient denominator falls below this fraction of its q.
  double min_denominator_fraction = 0.25;
  // A sample is flagged when its cone angle exceeds the calibrated one by more than this.
  double cone_margin_deg = 1.0;
  SpeedVariable speed_variable = SpeedVariable::kMach;
  std::vector<SpeedCalibration> speeds;  // ascending in speed_variable

  [[nodiscard]] Status Validate() const;
  // Value of speed_variable for the given conditions.
  [[nodiscard]] double SpeedValue(const FlowConditions& conditions) const;
  // Sorts speeds by speed_variable (call after building or reading).
  void SortSpeeds();
};

}  // namespace probecal
