#include "fit_options.hpp"

#include "probecal/core/delimited_text.hpp"

namespace probecal::app {
namespace {

const QString kMethod = QStringLiteral("method");
const QString kOrder = QStringLiteral("order");
const QString kCoefficients = QStringLiteral("coefficients");
const QString kSpeedVariable = QStringLiteral("speed-variable");
const QString kMaxCone = QStringLiteral("max-cone");
const QString kBinWidth = QStringLiteral("bin-width");
const QString kGate = QStringLiteral("gate");
const QString kFolds = QStringLiteral("folds");
const QString kMinDenominator = QStringLiteral("min-denominator");
const QString kKeepOutliers = QStringLiteral("keep-outliers");
const QString kOutlierSigma = QStringLiteral("outlier-sigma");
const QString kGateValidation = QStringLiteral("gate-validation");

Result<double> Number(const QCommandLineParser& p, const QString& name) {
  const auto v = text::ParseDouble(p.value(name).toStdString());
  if (!v) {
    return MakeError(
        ErrorCode::kInvalidArgument,
        "--" + name.toStdString() + ": '" + p.value(name).toStdString() + "' is not a number");
  }
  return *v;
}

}  // namespace

void AddFitOptions(QCommandLineParser& parser) {
  parser.addOption({kMethod,
                    QStringLiteral("Surface method: auto (per output the better of the two by "
                                   "leave-one-out cross-validation), poly (global polynomials) "
                                   "or local (local weighted least squares)."),
                    QStringLiteral("auto|poly|local"), QStringLiteral("auto")});
  parser.addOption({kOrder,
                    QStringLiteral("Polynomial order 1-8 (poly) or local degree 1-3; auto "
                                   "chooses per output by cross-validation."),
                    QStringLiteral("auto|N"), QStringLiteral("auto")});
  parser.addOption({kCoefficients, QStringLiteral("Coefficient definition."),
                    QStringLiteral("treaster-yocum|wide"), QStringLiteral("treaster-yocum")});
  parser.addOption({kSpeedVariable,
                    QStringLiteral("Variable multi-speed calibrations interpolate in."),
                    QStringLiteral("mach|reynolds|q"), QStringLiteral("mach")});
  parser.addOption({kMaxCone, QStringLiteral("Judge validation points up to this cone angle."),
                    QStringLiteral("deg"), QStringLiteral("20.5")});
  parser.addOption({kBinWidth, QStringLiteral("Width of the alpha/beta bins of the report."),
                    QStringLiteral("deg"), QStringLiteral("5")});
  parser.addOption({kFolds, QStringLiteral("Cross-validation folds for --order auto."),
                    QStringLiteral("k"), QStringLiteral("10")});
  parser.addOption({kMinDenominator,
                    QStringLiteral("Warn when the coefficient denominator is below this "
                                   "fraction of q."),
                    QStringLiteral("fraction"), QStringLiteral("0.25")});
  parser.addOption({kGate,
                    QStringLiteral("Acceptance limits, e.g. alpha_rmse=0.1,beta_rmse=0.1,"
                                   "q_rel_rmse=0.005 (also alpha_max, beta_max, q_rel_max, "
                                   "max_invalid). Exit code 3 when missed."),
                    QStringLiteral("limits")});
  parser.addOption(
      {kKeepOutliers, QStringLiteral("Fit every calibration point and flag no validation point "
                                     "(the outlier pass is off).")});
  parser.addOption({kOutlierSigma,
                    QStringLiteral("A point is flagged as bad beyond this many robust sigmas of "
                                   "its residual."),
                    QStringLiteral("sigma"), QStringLiteral("15")});
  parser.addOption({kGateValidation,
                    QStringLiteral("Validation points the gate judges: all, or clean (without "
                                   "the flagged ones)."),
                    QStringLiteral("all|clean"), QStringLiteral("all")});
}

Result<calibration::FitOptions> ReadFitOptions(const QCommandLineParser& p) {
  calibration::FitOptions o;
  auto method = ParseSurfaceMethod(p.value(kMethod).toStdString());
  if (!method) return std::unexpected(method.error());
  o.method = *method;
  if (p.value(kOrder) != QStringLiteral("auto")) {
    bool ok = false;
    const int order = p.value(kOrder).toInt(&ok);
    if (!ok) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "--order: '" + p.value(kOrder).toStdString() + "' is neither auto nor N");
    }
    o.order = order;
  }
  auto coef = ParseCoefficientDefinition(p.value(kCoefficients).toStdString());
  if (!coef) return std::unexpected(coef.error());
  o.coefficients = *coef;
  auto var = ParseSpeedVariable(p.value(kSpeedVariable).toStdString());
  if (!var) return std::unexpected(var.error());
  o.speed_variable = *var;
  auto cone = Number(p, kMaxCone);
  if (!cone) return std::unexpected(cone.error());
  o.validation_max_cone_deg = *cone;
  auto bins = Number(p, kBinWidth);
  if (!bins) return std::unexpected(bins.error());
  o.bin_width_deg = *bins;
  auto frac = Number(p, kMinDenominator);
  if (!frac) return std::unexpected(frac.error());
  o.min_denominator_fraction = *frac;
  bool folds_ok = false;
  o.cross_validation.folds = p.value(kFolds).toInt(&folds_ok);
  if (!folds_ok) return MakeError(ErrorCode::kInvalidArgument, "--folds: not an integer");
  if (p.isSet(kGate)) {
    auto gate = AcceptanceGate::Parse(p.value(kGate).toStdString());
    if (!gate) return std::unexpected(gate.error());
    o.gate = *gate;
  }
  o.outliers.enabled = !p.isSet(kKeepOutliers);
  auto sigma = Number(p, kOutlierSigma);
  if (!sigma) return std::unexpected(sigma.error());
  o.outliers.threshold_sigma = *sigma;
  const QString judged = p.value(kGateValidation);
  if (judged != QStringLiteral("all") && judged != QStringLiteral("clean")) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "--gate-validation: '" + judged.toStdString() + "' is neither all nor clean");
  }
  o.outliers.gate_without_flagged_validation = judged == QStringLiteral("clean");
  if (auto ok = o.Validate(); !ok) return std::unexpected(ok.error());
  return o;
}

}  // namespace probecal::app
