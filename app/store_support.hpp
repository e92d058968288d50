// The --db option shared by the commands that use the probe library, and the lookups they share.
#pragma once

#include <QCommandLineParser>

#include "probecal/calibration/probe_store.hpp"

namespace probecal::app {

void AddDbOption(QCommandLineParser& parser);
// --db PATH, else the default database (XDG data directory). Only the commands that put
// something into the library (probe add, import, sweep) pass kCreate; they say when they
// created it.
Result<calibration::ProbeStore> OpenStore(
    const QCommandLineParser& parser,
    calibration::ProbeStore::Access access = calibration::ProbeStore::Access::kExisting);

}  // namespace probecal::app
