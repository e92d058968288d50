// The --db option shared by the commands that use the probe library, and the lookups they share.
#pragma once

#include <QCommandLineParser>

#include "probecal/calibration/probe_store.hpp"

namespace probecal::app {

void AddDbOption(QCommandLineParser& parser);
// --db PATH, else the default database (XDG data directory).
Result<calibration::ProbeStore> OpenStore(const QCommandLineParser& parser);

}  // namespace probecal::app
