// The calibration plots shared by the GUI panels and the PDF reports: the measured grid over the
// angle plane, the Cp_pitch-Cp_yaw spider, a fitted surface as a colour map over the coefficient
// plane, and the validation error per angle bin as a colour map.
#pragma once

#include <QString>

#include <vector>

#include "probecal/calibration/calibration_compare.hpp"
#include "probecal/calibration/sweep_point.hpp"
#include "probecal/core/probe_calibration.hpp"
#include "probecal/core/validation.hpp"

namespace probecal::ui {

class PlotView;

// Measured points in (beta, alpha), grid / reference / validation points in their own colours.
void DrawMeasuredGrid(PlotView* plot, const std::vector<calibration::SweepPoint>& points);
// Cp_pitch against Cp_yaw of the points (Treaster-Yocum unless `definition` says otherwise).
void DrawSpider(PlotView* plot, const std::vector<calibration::SweepPoint>& points,
                CoefficientDefinition definition, const PortMap& ports);
// One output of a polynomial speed calibration over its fitted coefficient range; cells whose
// (alpha, beta) lie beyond the calibrated cone are left empty. False for local surfaces.
bool DrawCoefficientSurface(PlotView* plot, const SpeedCalibration& speed, SurfaceOutput output,
                            const QString& title);
// B - A in alpha of a version comparison over the coefficient plane (symmetric colour range).
void DrawVersionDifference(PlotView* plot, const calibration::CompareReport& report,
                           const QString& title);
// The per-bin RMSE of alpha (or beta) over the (beta, alpha) plane.
void DrawErrorMap(PlotView* plot, const ValidationReport& report, bool alpha, const QString& title);

}  // namespace probecal::ui
