// The flight report (probecal report flight): the flight and its calibration, the clock offsets
// of the alignment, the biases of paper 000 with their uncertainties, the wind before and after
// the correction, the spectra, the wind profiles of the loiter levels and the ground-reference
// comparison, drawn with the Flight panel's plots.
#pragma once

#include <memory>

#include "probecal/calibration/flight_analysis.hpp"
#include "probecal/ui/report_writer.hpp"

namespace probecal::ui {

std::unique_ptr<ReportWriter> BuildFlightReport(const calibration::FlightAnalysis& analysis);

}  // namespace probecal::ui
