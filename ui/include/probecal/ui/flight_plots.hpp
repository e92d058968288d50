// The flight plots shared by the Flight panel and the flight report: the aligned streams, the
// horizontal wind before and after the bias correction (with the ground reference when there is
// one), the spectra of the horizontal speed, the wind profiles of the loiter levels, and the
// table of the biases with their uncertainties.
#pragma once

#include <QList>
#include <QStringList>

#include "probecal/calibration/flight_analysis.hpp"

namespace probecal::ui {

class PlotView;

void DrawAlignedStreams(PlotView* plot, const calibration::FlightAnalysis& a);
void DrawWindBeforeAfter(PlotView* plot, const calibration::FlightAnalysis& a);
void DrawSpeedSpectra(PlotView* plot, const calibration::FlightAnalysis& a);
// The wind speed or direction of each loiter level against its height, as the field draws a
// profile (issue 20): the level's mean as a point, its spread (1 sigma) as a thin bar and the
// uncertainty of the mean as a thick one, before and after the correction drawn side by side
// (a small height offset apart), the ground reference at its height; the height axis names its
// datum. No levels: the placeholder says why.
enum class ProfileQuantity { kSpeed, kDirection };
void DrawWindProfile(PlotView* plot, const calibration::FlightAnalysis& a, ProfileQuantity what);
// Rows of the Delta-epsilon table (header first): parameter, estimate, uncertainty.
QList<QStringList> BiasTableRows(const calibration::FlightAnalysis& a);
// Rows of the clock offsets of the alignment (header first): stream, method, offset, its 1 sigma,
// drift, the reference's lag found (probe against the autopilot airspeed), and the signals tied.
QList<QStringList> OffsetTableRows(const calibration::FlightAnalysis& a);
// Rows of the ground-reference comparison (header first), before and after.
QList<QStringList> ReferenceTableRows(const calibration::FlightAnalysis& a);

}  // namespace probecal::ui
