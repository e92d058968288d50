// Fit orchestration: from calibration points of one or more speeds to a ProbeCalibration, judged
// on validation points the fit never saw. Per speed: compute coefficients, choose surface orders
// by cross-validation (or take the one given), fit alpha, beta, Cp_total, Cp_static by global
// polynomials, local weighted least squares, or (auto, the default) whichever of the two
// leave-one-out cross-validates better per output over all speeds; bad calibration points are
// found and left out (fit_outliers.hpp); then apply the finished calibration to every validation
// point, flag bad ones the same way, and report the errors with and without them.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "probecal/calibration/calibration_points.hpp"
#include "probecal/calibration/fit_outliers.hpp"
#include "probecal/core/local_surface.hpp"
#include "probecal/core/probe_calibration.hpp"
#include "probecal/core/progress.hpp"
#include "probecal/core/surface_fit.hpp"
#include "probecal/core/validation.hpp"

namespace probecal::calibration {

struct FitOptions {
  SurfaceMethod method = SurfaceMethod::kAuto;
  // poly: 1..8, local: degree 1..3 (not with auto); empty = chosen by cross-validation
  std::optional<int> order;
  CoefficientDefinition coefficients = CoefficientDefinition::kTreasterYocum;
  OrderSelectionOptions cross_validation;
  LocalSurfaceOptions local;
  SpeedVariable speed_variable = SpeedVariable::kMach;
  double min_denominator_fraction = 0.25;
  // Validation points up to this cone angle are judged. 20.5 keeps the nominal 20 deg ring
  // (measured at 19.99-20.01 deg in the Aeroprobe files).
  double validation_max_cone_deg = 20.5;
  double bin_width_deg = 5.0;
  AcceptanceGate gate;
  OutlierOptions outliers;

  [[nodiscard]] Status Validate() const;
};

struct SpeedFitReport {
  std::string source;
  double mach_nominal = 0.0;
  std::array<int, kSurfaceOutputCount> orders{};
  OutputMethods methods{};
  // Leave-one-out RMSE per output of each method on this speed's fit points (NaN: not fitted).
  std::array<double, kSurfaceOutputCount> loo_rmse_poly{}, loo_rmse_local{};
  std::size_t n_fit = 0;  // points fitted (without the flagged ones)
  std::size_t n_validation = 0;
  std::size_t low_denominator_fit_points = 0;
  ValidationReport validation;  // this speed's validation points through the whole calibration
  ValidationReport validation_without_flagged;
  std::vector<FlaggedPoint> flagged_fit;         // left out of the fit
  std::vector<FlaggedPoint> flagged_validation;  // in `validation`, not in `..._without_flagged`
};

struct FitResult {
  ProbeCalibration calibration;
  ValidationReport validation;  // all validation points of all speeds
  ValidationReport validation_without_flagged;
  std::vector<SpeedFitReport> speeds;  // in calibration (ascending speed) order
  GateVerdict gate;
  std::vector<std::string> warnings;
  std::size_t n_fit = 0;
  std::size_t n_validation = 0;
};

Result<FitResult> FitProbeCalibration(const ProbeDescription& probe,
                                      const std::vector<SpeedData>& speeds,
                                      const FitOptions& options,
                                      const ProgressCallback& progress = {});

// Applies `calibration` to points and compares with their truth.
Result<ValidationReport> ValidateCalibration(const ProbeCalibration& calibration,
                                             const CalibrationPoints& points, double bin_width_deg);

// Conditions of a speed from its fit points (means; density from p, T, RH).
FlowConditions ConditionsFromPoints(const CalibrationPoints& points, double mach_nominal,
                                    const ProbeDescription& probe);

}  // namespace probecal::calibration
