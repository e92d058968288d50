// The subcommands of the `probecal` executable. Each takes its arguments (arguments[0] is the
// subcommand name) and returns the process exit code (cli_support.hpp).
#pragma once

#include <QStringList>

namespace probecal::app {

int RunFit(const QStringList& arguments);
int RunApply(const QStringList& arguments);
int RunSurvey(const QStringList& arguments);
int RunPcfExport(const QStringList& arguments);
int RunRig(const QStringList& arguments);
int RunSimulateRig(const QStringList& arguments);

}  // namespace probecal::app
