// probecal pcf-export: write the calibration or validation points of a PCF file as an `apply`
// input table (P1..P5[Pa], Pref[Pa], T[K]) with the true angles and q as pass-through columns, so
// apply can be checked against the fit's own validation.
#include <QCommandLineParser>

#include <cstdio>

#include "cli_support.hpp"
#include "commands.hpp"
#include "probecal/calibration/calibration_points.hpp"
#include "probecal/calibration/pcf_reader.hpp"
#include "probecal/calibration/pressure_table.hpp"
#include "probecal/core/delimited_text.hpp"
#include "probecal/core/file_io.hpp"

namespace probecal::app {

int RunPcfExport(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.setApplicationDescription(
      QStringLiteral("Export the points of a PCF file as a `probecal apply` input table."));
  parser.addOption({QStringLiteral("pcf"), QStringLiteral("PCF file."), QStringLiteral("FILE")});
  parser.addOption({QStringLiteral("points"), QStringLiteral("Which points."),
                    QStringLiteral("validation|calibration"), QStringLiteral("validation")});
  parser.addOption({QStringLiteral("max-cone"),
                    QStringLiteral("Only points up to this cone angle."), QStringLiteral("deg"),
                    QStringLiteral("20.5")});
  parser.addOption({{QStringLiteral("o"), QStringLiteral("output")},
                    QStringLiteral("Output CSV."),
                    QStringLiteral("OUT.csv")});
  int code = 0;
  if (!ParseOrExplain(parser, arguments, code)) return code;
  const std::string pcf_path = PathValue(parser, QStringLiteral("pcf"));
  const std::string out_path = PathValue(parser, QStringLiteral("output"));
  if (pcf_path.empty() || out_path.empty()) {
    return FailUsage("pcf-export", QStringLiteral("--pcf and -o are required"));
  }
  if (int rc = RefuseOutput("pcf-export", out_path, {pcf_path}); rc != 0) return rc;
  const QString which = parser.value(QStringLiteral("points"));
  if (which != QStringLiteral("validation") && which != QStringLiteral("calibration")) {
    return FailUsage("pcf-export", QStringLiteral("--points is validation or calibration"));
  }
  const auto max_cone = text::ParseDouble(parser.value(QStringLiteral("max-cone")).toStdString());
  if (!max_cone || !(*max_cone > 0.0)) {
    return FailUsage("pcf-export", QStringLiteral("--max-cone must be a positive number"));
  }
  auto pcf = calibration::ReadPcfFile(pcf_path);
  if (!pcf) return Fail("pcf-export", pcf.error());
  const ProbeDescription probe = calibration::ProbeFromPcf(*pcf);
  const calibration::SpeedData data = calibration::SpeedDataFromPcf(*pcf, probe.ports);
  const calibration::CalibrationPoints pts =
      (which == QStringLiteral("validation") ? data.validation : data.fit).WithMaxCone(*max_cone);
  // Hole numbers back from roles, so the table reads like the instrument's own numbering.
  const std::vector<double>* by_hole[5] = {};
  by_hole[probe.ports.centre - 1] = &pts.centre;
  by_hole[probe.ports.right - 1] = &pts.right;
  by_hole[probe.ports.left - 1] = &pts.left;
  by_hole[probe.ports.down - 1] = &pts.down;
  by_hole[probe.ports.up - 1] = &pts.up;
  using calibration::FormatNumber;
  std::string out =
      "line,Theta[deg],Phi[deg],alpha_true[deg],beta_true[deg],q_true[Pa],P1[Pa],P2[Pa],P3[Pa],"
      "P4[Pa],P5[Pa],Pref[Pa],T[K]\n";
  const std::vector<double> q = pts.DynamicPressure();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    out += std::to_string(pts.source_line[i]);
    for (double v : {pts.cone_deg[i], pts.roll_deg[i], pts.alpha_deg[i], pts.beta_deg[i], q[i]}) {
      out += "," + FormatNumber(v);
    }
    for (const auto* hole : by_hole) out += "," + FormatNumber((*hole)[i]);
    out +=
        "," + FormatNumber(pts.reference_abs[i]) + "," + FormatNumber(pts.temperature_k[i]) + "\n";
  }
  if (auto ok = WriteFileAtomically(out_path, out); !ok) {
    return Fail("pcf-export", ok.error(), kExitFailure);
  }
  std::fprintf(stderr, "probecal pcf-export: %zu %s points -> %s\n", pts.size(), qPrintable(which),
               out_path.c_str());
  return kExitOk;
}

}  // namespace probecal::app
