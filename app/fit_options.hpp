// Command-line options shared by `fit` and `survey`: method, order, coefficient definition,
// speed variable, validation cone, bins and the acceptance gate; the fit report; the fit of a
// library probe's sweeps (`fit --probe NAME`).
#pragma once

#include <QCommandLineParser>

#include "probecal/calibration/fit.hpp"

namespace probecal::app {

void AddFitOptions(QCommandLineParser& parser);
Result<calibration::FitOptions> ReadFitOptions(const QCommandLineParser& parser);

// The validation table of a fit, as `probecal fit` prints it (the probe by its library name
// when it has one, with its serial).
void PrintFitReport(const calibration::FitResult& fit, double max_cone, bool bins,
                    std::string_view probe_name = {});

// `probecal fit --probe NAME [--sweep ID...]`: fits the probe's stored sweeps (one speed per
// nominal Mach) and stores the calibration as the probe's next version (when it passes --gate).
int FitFromStore(const QCommandLineParser& parser, const calibration::FitOptions& options,
                 const QStringList& arguments);

}  // namespace probecal::app
