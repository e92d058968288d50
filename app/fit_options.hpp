// Command-line options shared by `fit` and `survey`: method, order, coefficient definition,
// speed variable, validation cone, bins and the acceptance gate.
#pragma once

#include <QCommandLineParser>

#include "probecal/calibration/fit.hpp"

namespace probecal::app {

void AddFitOptions(QCommandLineParser& parser);
Result<calibration::FitOptions> ReadFitOptions(const QCommandLineParser& parser);

}  // namespace probecal::app
