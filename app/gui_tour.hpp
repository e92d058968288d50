// The GUI tour behind the panel screenshots (probecal gui --tour DIR); see gui_tour.cpp.
#pragma once

#include <QString>

namespace probecal::app {

// Needs a QApplication. Returns the process exit code.
int RunGuiTour(const QString& dir, const QString& db, const QString& plan_path,
               const QString& flight_path);

}  // namespace probecal::app
