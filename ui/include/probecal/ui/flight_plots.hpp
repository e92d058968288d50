// The flight plots shared by the Flight panel and the flight report: the aligned streams, the
// horizontal wind before and after the bias correction (with the ground reference when there is
// one), the spectra of the horizontal speed, the altitude profiles, and the table of the biases
// with their uncertainties.
#pragma once

#include <QList>
#include <QStringList>

#include "probecal/calibration/flight_analysis.hpp"

namespace probecal::ui {

class PlotView;

void DrawAlignedStreams(PlotView* plot, const calibration::FlightAnalysis& a);
void DrawWindBeforeAfter(PlotView* plot, const calibration::FlightAnalysis& a);
void DrawSpeedSpectra(PlotView* plot, const calibration::FlightAnalysis& a);
void DrawAltitudeProfiles(PlotView* plot, const calibration::FlightAnalysis& a);
// Rows of the Delta-epsilon table (header first): parameter, estimate, uncertainty.
QList<QStringList> BiasTableRows(const calibration::FlightAnalysis& a);
// Rows of the ground-reference comparison (header first), before and after.
QList<QStringList> ReferenceTableRows(const calibration::FlightAnalysis& a);

}  // namespace probecal::ui
