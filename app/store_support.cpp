#include "store_support.hpp"

namespace probecal::app {

void AddDbOption(QCommandLineParser& parser) {
  parser.addOption({QStringLiteral("db"),
                    QStringLiteral("Probe library database (default: "
                                   "$XDG_DATA_HOME/probecal/probecal.db or "
                                   "~/.local/share/probecal/probecal.db)."),
                    QStringLiteral("PATH")});
}

Result<calibration::ProbeStore> OpenStore(const QCommandLineParser& parser) {
  const std::filesystem::path path =
      parser.isSet(QStringLiteral("db"))
          ? std::filesystem::path(parser.value(QStringLiteral("db")).toStdString())
          : calibration::ProbeStore::DefaultPath();
  return calibration::ProbeStore::Open(path);
}

}  // namespace probecal::app
