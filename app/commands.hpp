// The subcommands of the `probecal` executable. Each takes its arguments (arguments[0] is the
// subcommand name) and returns the process exit code (cli_support.hpp).
#pragma once

#include <QStringList>

namespace probecal::app {

int RunGui(int argc, char** argv);     // QApplication: takes the process arguments
int RunReport(int argc, char** argv);  // QApplication on the offscreen platform
int RunFit(const QStringList& arguments);
int RunApply(const QStringList& arguments);
int RunSurvey(const QStringList& arguments);
int RunPcfExport(const QStringList& arguments);
int RunRig(const QStringList& arguments);
int RunSimulateRig(const QStringList& arguments);
int RunSweep(const QStringList& arguments);
int RunProbe(const QStringList& arguments);
int RunCalibrations(const QStringList& arguments);
int RunImport(const QStringList& arguments);
int ImportCalibration(const QStringList& arguments);  // import calibration FILE
int RunExportCalibration(const QStringList& arguments);
int RunCompare(const QStringList& arguments);
int RunStepResponse(const QStringList& arguments);
int RunLog(const QStringList& arguments);     // log info|export
int RunFlight(const QStringList& arguments);  // flight process
int RunSimulateFlight(const QStringList& arguments);

}  // namespace probecal::app
