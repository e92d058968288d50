#include "probecal/ui/fit_panel.hpp"

#include <algorithm>

#include <QComboBox>
#include <QCoreApplication>
#include <QDateTime>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>
#include <QtConcurrent/QtConcurrentRun>

#include "probecal/calibration/calibration_file.hpp"
#include "probecal/ui/calibration_plots.hpp"
#include "probecal/ui/plot_view.hpp"
#include "widget_support.hpp"

namespace probecal::ui {

FitPanel::FitPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QHBoxLayout(this);
  auto* left = new QVBoxLayout;
  auto* box = new QGroupBox(tr("Fit"), this);
  auto* form = new QFormLayout(box);
  probe_ = new QComboBox(this);
  probe_->setEditable(true);
  definition_ = new QComboBox(this);
  definition_->addItem(tr("Treaster-Yocum"));
  definition_->addItem(tr("wide angle (smoothed lower-of-pair)"));
  method_ = new QComboBox(this);
  method_->addItem(tr("automatic (the better by cross-validation, per output)"));
  method_->addItem(tr("polynomial surfaces"));
  method_->addItem(tr("local weighted least squares"));
  order_ = new QSpinBox(this);
  order_->setRange(0, 8);
  order_->setSpecialValueText(tr("by cross-validation"));
  probe_->setObjectName(QStringLiteral("fit_probe"));
  definition_->setObjectName(QStringLiteral("fit_coefficients"));
  method_->setObjectName(QStringLiteral("fit_method"));
  order_->setObjectName(QStringLiteral("fit_order"));
  form->addRow(tr("Probe"), probe_);
  form->addRow(tr("Coefficients"), definition_);
  form->addRow(tr("Method"), method_);
  form->addRow(tr("Order / degree"), order_);
  auto* buttons = new QHBoxLayout;
  fit_ = new QPushButton(tr("Fit"), this);
  cancel_ = new QPushButton(tr("Cancel"), this);
  accept_ = new QPushButton(tr("Accept as new version"), this);
  fit_->setObjectName(QStringLiteral("fit"));
  accept_->setObjectName(QStringLiteral("accept"));
  buttons->addWidget(fit_);
  buttons->addWidget(cancel_);
  buttons->addWidget(accept_);
  form->addRow(QString(), buttons);
  left->addWidget(box);
  table_ = new QTableWidget(3, 5, this);
  table_->setHorizontalHeaderLabels(
      {tr("n"), tr("RMSE"), tr("max |e|"), tr("p95 |e|"), tr("bias")});
  table_->setVerticalHeaderLabels({tr("alpha (deg)"), tr("beta (deg)"), tr("q (%)")});
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  left->addWidget(new QLabel(tr("Validation on points the fit never saw"), this));
  left->addWidget(table_);
  message_ = new QLabel(this);
  message_->setWordWrap(true);
  left->addWidget(message_);
  left->addStretch();
  layout->addLayout(left, 0);
  auto* maps = new QGridLayout;
  alpha_surface_ = new PlotView(this);
  beta_surface_ = new PlotView(this);
  alpha_map_ = new PlotView(this);
  beta_map_ = new PlotView(this);
  // What each plot will show (issue 20: no empty axes before the first fit).
  alpha_surface_->setPlaceholder(tr("fit a probe to see its fitted alpha surface"));
  beta_surface_->setPlaceholder(tr("fit a probe to see its fitted beta surface"));
  alpha_map_->setPlaceholder(tr("fit a probe to see the alpha error map of its validation points"));
  beta_map_->setPlaceholder(tr("fit a probe to see the beta error map of its validation points"));
  maps->addWidget(alpha_surface_, 0, 0);
  maps->addWidget(beta_surface_, 0, 1);
  maps->addWidget(alpha_map_, 1, 0);
  maps->addWidget(beta_map_, 1, 1);
  layout->addLayout(maps, 1);

  connect(fit_, &QPushButton::clicked, this, [this] { startFit(); });
  connect(cancel_, &QPushButton::clicked, this, &FitPanel::cancelFit);
  connect(accept_, &QPushButton::clicked, this, [this] { acceptFit(); });
  connect(&watcher_, &QFutureWatcher<FitOutcome>::finished, this, &FitPanel::OnFitDone);
  cancel_->setEnabled(false);
  accept_->setEnabled(false);
}

FitPanel::~FitPanel() {
  cancelFit();
  watcher_.waitForFinished();  // the fit checks the flag at every progress step
}

void FitPanel::setStorePath(const QString& path) {
  store_path_ = path;
  if (auto ok = FillProbeNames(probe_, path, QString()); !ok) {
    ShowError(QString::fromStdString(ok.error().ToString()));
  }
}

void FitPanel::setProbeName(const QString& name) { probe_->setCurrentText(name); }

calibration::FitOptions FitPanel::options() const {
  calibration::FitOptions o;
  o.coefficients = definition_->currentIndex() == 1 ? CoefficientDefinition::kWideAngle
                                                    : CoefficientDefinition::kTreasterYocum;
  constexpr SurfaceMethod kMethods[] = {SurfaceMethod::kAuto, SurfaceMethod::kPolynomial,
                                        SurfaceMethod::kLocal};
  o.method = kMethods[std::clamp(method_->currentIndex(), 0, 2)];
  if (order_->value() > 0) o.order = order_->value();
  return o;
}

bool FitPanel::startFit() {
  if (busy()) return false;
  const calibration::FitOptions o = options();
  if (auto ok = o.Validate(); !ok) {
    ShowError(QString::fromStdString(ok.error().ToString()));
    return false;
  }
  const std::string path = store_path_.toStdString();
  const std::string probe = probe_->currentText().trimmed().toStdString();
  cancel_flag_ = std::make_shared<std::atomic<bool>>(false);
  auto cancel = cancel_flag_;
  outcome_ = {};
  fit_->setEnabled(false);
  cancel_->setEnabled(true);
  accept_->setEnabled(false);
  message_->setText(tr("fitting %1 ...").arg(QString::fromStdString(probe)));
  // The worker opens its own connection to the library: nothing is shared with the UI thread.
  watcher_.setFuture(QtConcurrent::run([path, probe, o, cancel]() -> FitOutcome {
    FitOutcome out;
    auto store = calibration::ProbeStore::Open(path);
    if (!store) {
      out.error = QString::fromStdString(store.error().ToString());
      return out;
    }
    auto input = calibration::GatherSweepsForFit(*store, probe);
    if (!input) {
      out.error = QString::fromStdString(input.error().ToString());
      return out;
    }
    auto fit = calibration::FitProbeCalibration(
        input->description, input->speeds, o,
        [cancel](double, std::string_view) { return !cancel->load(); });
    if (!fit) {
      out.error = QString::fromStdString(fit.error().ToString());
      return out;
    }
    out.input = std::move(*input);
    out.fit = std::move(*fit);
    return out;
  }));
  return true;
}

void FitPanel::cancelFit() {
  if (cancel_flag_) cancel_flag_->store(true);
}

void FitPanel::OnFitDone() {
  outcome_ = watcher_.result();
  fit_->setEnabled(true);
  cancel_->setEnabled(false);
  if (!outcome_.fit) {
    ShowError(outcome_.error);
    Q_EMIT fitFinished(false);
    return;
  }
  ShowValidation(*outcome_.fit);
  accept_->setEnabled(outcome_.fit->gate.passed);
  Q_EMIT fitFinished(true);
}

void FitPanel::ShowValidation(const calibration::FitResult& fit) {
  const ValidationReport& v = fit.validation;
  const ErrorStats* rows[] = {&v.alpha_deg, &v.beta_deg, &v.q_rel};
  for (int r = 0; r < 3; ++r) {
    const double scale = r == 2 ? 100.0 : 1.0;
    const ErrorStats& e = *rows[r];
    const double values[] = {e.rmse, e.max_abs, e.p95_abs, e.bias};
    table_->setItem(r, 0, new QTableWidgetItem(QString::number(e.n)));
    for (int c = 0; c < 4; ++c) {
      table_->setItem(r, c + 1, new QTableWidgetItem(QString::number(scale * values[c], 'f', 4)));
    }
  }
  QString text = tr("%1 fit points, %2 validation points; ").arg(fit.n_fit).arg(fit.n_validation);
  // Issue 21: the method and order per output, and the points the outlier pass flagged.
  if (!fit.speeds.empty()) {
    QStringList outputs;
    const auto& r = fit.speeds.front();
    for (int j = 0; j < kSurfaceOutputCount; ++j) {
      outputs << tr("%1 %2 %3")
                     .arg(QString::fromUtf8(OutputName(j).data(),
                                            static_cast<int>(OutputName(j).size())))
                     .arg(QString::fromUtf8(ToString(r.methods[j]).data(),
                                            static_cast<int>(ToString(r.methods[j]).size())))
                     .arg(r.orders[j]);
    }
    text += tr("surfaces: %1; ").arg(outputs.join(QStringLiteral(", ")));
  }
  std::size_t flagged_fit = 0, flagged_validation = 0;
  for (const auto& r : fit.speeds) {
    flagged_fit += r.flagged_fit.size();
    flagged_validation += r.flagged_validation.size();
  }
  if (flagged_fit + flagged_validation > 0) {
    text += tr("%1 calibration points left out and %2 validation points flagged as bad "
               "(validation without them: alpha %3, beta %4 deg RMSE); ")
                .arg(flagged_fit)
                .arg(flagged_validation)
                .arg(fit.validation_without_flagged.alpha_deg.rmse, 0, 'f', 4)
                .arg(fit.validation_without_flagged.beta_deg.rmse, 0, 'f', 4);
  }
  if (fit.gate.passed) {
    text += tr("gate passed.");
  } else {
    text += tr("gate FAILED:");
    for (const auto& f : fit.gate.failures)
      text += QStringLiteral("\n  ") + QString::fromStdString(f);
  }
  message_->setText(text);
  if (!fit.calibration.speeds.empty()) {
    const auto& speed = fit.calibration.speeds.front();
    DrawCoefficientSurface(alpha_surface_, speed, SurfaceOutput::kAlpha, tr("fitted alpha (deg)"));
    DrawCoefficientSurface(beta_surface_, speed, SurfaceOutput::kBeta, tr("fitted beta (deg)"));
  }
  DrawErrorMap(alpha_map_, v, true, tr("alpha error RMSE (deg)"));
  DrawErrorMap(beta_map_, v, false, tr("beta error RMSE (deg)"));
}

bool FitPanel::acceptFit() {
  if (!outcome_.fit || !outcome_.input) {
    ShowError(tr("no fit to accept"));
    return false;
  }
  if (!outcome_.fit->gate.passed) {
    ShowError(tr("the fit missed its acceptance gate; it is not stored"));
    return false;
  }
  calibration::Provenance provenance;
  provenance.created_utc = QDateTime::currentDateTimeUtc().toString(Qt::ISODate).toStdString();
  provenance.software = "probecal " + QCoreApplication::applicationVersion().toStdString();
  provenance.command = "probecal GUI: Fit panel, probe " + outcome_.input->probe.name;
  const calibration::CalibrationDocument doc =
      calibration::MakeDocument(*outcome_.fit, std::move(provenance));
  auto store = calibration::ProbeStore::Open(store_path_.toStdString());
  if (!store) {
    ShowError(QString::fromStdString(store.error().ToString()));
    return false;
  }
  auto stored = store->AddCalibration(outcome_.input->probe.id, doc, outcome_.input->sweep_ids);
  if (!stored) {
    ShowError(QString::fromStdString(stored.error().ToString()));
    return false;
  }
  stored_version_ = stored->version;
  const QString probe = QString::fromStdString(outcome_.input->probe.name);
  message_->setText(message_->text() +
                    tr("\nstored as %1 version %2").arg(probe).arg(stored_version_));
  accept_->setEnabled(false);
  Q_EMIT calibrationStored(probe, stored_version_);
  return true;
}

void FitPanel::ShowError(const QString& message) {
  last_error_ = message;
  message_->setText(ErrorHtml(message));
}

}  // namespace probecal::ui
