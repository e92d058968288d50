#include "store_support.hpp"

#include <cstdio>

#include "cli_support.hpp"

namespace probecal::app {

void AddDbOption(QCommandLineParser& parser) {
  parser.addOption({QStringLiteral("db"),
                    QStringLiteral("Probe library database (default: "
                                   "$XDG_DATA_HOME/probecal/probecal.db or "
                                   "~/.local/share/probecal/probecal.db)."),
                    QStringLiteral("PATH")});
}

Result<calibration::ProbeStore> OpenStore(const QCommandLineParser& parser,
                                          calibration::ProbeStore::Access access) {
  const std::filesystem::path path =
      parser.isSet(QStringLiteral("db"))
          ? std::filesystem::path(PathValue(parser, QStringLiteral("db")))
          : calibration::ProbeStore::DefaultPath();
  std::error_code ec;
  const bool existed = std::filesystem::exists(path, ec);
  auto store = calibration::ProbeStore::Open(path, access);
  if (store && !existed)
    std::fprintf(stderr, "probecal: created the probe library %s\n", path.c_str());
  return store;
}

}  // namespace probecal::app
