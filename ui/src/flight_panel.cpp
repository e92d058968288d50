#include "probecal/ui/flight_panel.hpp"

#include <QCheckBox>
#include <QFileDialog>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QMetaObject>
#include <QPointer>
#include <QProgressBar>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>
#include <QtConcurrent/QtConcurrentRun>

#include "probecal/ui/flight_plots.hpp"
#include "probecal/ui/plot_view.hpp"
#include "widget_support.hpp"

namespace probecal::ui {
namespace {

// `tooltip_column`: a column of long texts shown as the tooltip of each row's first cell instead.
void Fill(QTableWidget* table, QList<QStringList> rows, int tooltip_column = -1) {
  QStringList tips;
  if (tooltip_column >= 0) {
    for (QStringList& row : rows) tips << row.takeAt(tooltip_column);
  }
  table->clear();
  table->setRowCount(static_cast<int>(rows.size()) - 1);
  table->setColumnCount(rows.isEmpty() ? 0 : static_cast<int>(rows[0].size()));
  if (rows.isEmpty()) return;
  table->setHorizontalHeaderLabels(rows[0]);
  for (int r = 1; r < rows.size(); ++r) {
    for (int c = 0; c < rows[r].size(); ++c) {
      auto* item = new QTableWidgetItem(rows[r][c]);
      if (c == 0 && !tips.isEmpty()) item->setToolTip(tips[r]);
      table->setItem(r - 1, c, item);
    }
  }
  WidenToContents(table);  // every column and header readable (issue 20)
}

QTableWidget* NewTable(QWidget* parent) {
  auto* t = new QTableWidget(parent);
  t->setEditTriggers(QAbstractItemView::NoEditTriggers);
  t->verticalHeader()->setVisible(false);
  t->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  t->horizontalHeader()->setStretchLastSection(true);
  return t;
}

}  // namespace

FlightPanel::FlightPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QHBoxLayout(this);
  auto* left = new QVBoxLayout;
  auto* row = new QHBoxLayout;
  config_ = new QLineEdit(this);
  config_->setPlaceholderText(tr("flight configuration (FLIGHT.json)"));
  auto* browse = new QPushButton(tr("Open..."), this);
  row->addWidget(config_);
  row->addWidget(browse);
  left->addLayout(row);
  correct_ = new QCheckBox(tr("Bias correction (paper 000: dtheta, dphi, dgamma, zeta, dt)"), this);
  correct_->setChecked(true);
  left->addWidget(correct_);
  auto* buttons = new QHBoxLayout;
  process_ = new QPushButton(tr("Process flight"), this);
  process_->setObjectName(QStringLiteral("process_flight"));
  cancel_ = new QPushButton(tr("Cancel"), this);
  cancel_->setEnabled(false);
  buttons->addWidget(process_);
  buttons->addWidget(cancel_);
  left->addLayout(buttons);
  progress_ = new QProgressBar(this);
  progress_->setRange(0, 1000);
  left->addWidget(progress_);
  left->addWidget(new QLabel(tr("Clock offsets (stream + offset = autopilot clock)"), this));
  offsets_ = NewTable(this);
  offsets_->setObjectName(QStringLiteral("offset_table"));
  left->addWidget(offsets_);
  left->addWidget(new QLabel(tr("Biases (corrected = measured + delta)"), this));
  biases_ = NewTable(this);
  biases_->setObjectName(QStringLiteral("bias_table"));
  left->addWidget(biases_);
  left->addWidget(new QLabel(tr("Ground reference"), this));
  reference_ = NewTable(this);
  left->addWidget(reference_);
  message_ = new QLabel(this);
  message_->setWordWrap(true);
  left->addWidget(message_);
  layout->addLayout(left, 0);
  auto* plots = new QGridLayout;
  streams_ = new PlotView(this);
  wind_ = new PlotView(this);
  spectra_ = new PlotView(this);
  speed_profile_ = new PlotView(this);
  direction_profile_ = new PlotView(this);
  streams_->setObjectName(QStringLiteral("streams_plot"));
  speed_profile_->setObjectName(QStringLiteral("speed_profile_plot"));
  direction_profile_->setObjectName(QStringLiteral("direction_profile_plot"));
  // What each plot will show once a flight is processed (issue 20: no empty axes).
  const QString after = tr(" appear here once a flight is processed");
  streams_->setPlaceholder(tr("the INS ground speed and the probe airspeed") + after);
  wind_->setPlaceholder(tr("the horizontal wind before and after the correction") + after);
  spectra_->setPlaceholder(tr("the spectra of the horizontal wind speed") + after);
  speed_profile_->setPlaceholder(tr("the wind speed of each loiter level") + after);
  direction_profile_->setPlaceholder(tr("the wind direction of each loiter level") + after);
  plots->addWidget(streams_, 0, 0);
  plots->addWidget(wind_, 0, 1, 1, 2);
  plots->addWidget(spectra_, 1, 0);
  plots->addWidget(speed_profile_, 1, 1);
  plots->addWidget(direction_profile_, 1, 2);
  layout->addLayout(plots, 1);

  connect(browse, &QPushButton::clicked, this, [this] {
    const QString path = OpenFileName(this, tr("Flight configuration"), tr("Flight (*.json)"));
    if (!path.isEmpty()) config_->setText(path);
  });
  connect(process_, &QPushButton::clicked, this, [this] { startProcessing(); });
  connect(cancel_, &QPushButton::clicked, this, &FlightPanel::cancel);
  connect(&watcher_, &QFutureWatcher<FlightOutcome>::finished, this, &FlightPanel::OnDone);
}

FlightPanel::~FlightPanel() {
  cancel();
  watcher_.waitForFinished();
}

void FlightPanel::setStorePath(const QString& path) { store_path_ = path; }
void FlightPanel::setConfigPath(const QString& path) { config_->setText(path); }
QString FlightPanel::configPath() const { return config_->text(); }

bool FlightPanel::startProcessing() {
  if (busy()) return false;
  const QString path = config_->text().trimmed();
  if (path.isEmpty()) {
    ShowError(tr("open a flight configuration first"));
    return false;
  }
  calibration::FlightAnalysisOptions o;
  o.correct = correct_->isChecked();
  o.default_database = store_path_.toStdString();
  cancel_flag_ = std::make_shared<std::atomic<bool>>(false);
  auto flag = cancel_flag_;
  QPointer<QProgressBar> bar = progress_;
  process_->setEnabled(false);
  cancel_->setEnabled(true);
  progress_->setValue(0);
  message_->setText(tr("processing %1 ...").arg(path));
  watcher_.setFuture(QtConcurrent::run([path, o, flag, bar]() -> FlightOutcome {
    FlightOutcome out;
    auto progress = [flag, bar](double f, std::string_view) {
      QMetaObject::invokeMethod(
          bar,
          [bar, f] {
            if (bar) bar->setValue(static_cast<int>(1000 * f));
          },
          Qt::QueuedConnection);
      return !flag->load();
    };
    auto a = calibration::AnalyseFlight(path.toStdString(), o, progress);
    if (!a) {
      out.error = QString::fromStdString(a.error().ToString());
    } else {
      out.analysis = std::move(*a);
    }
    return out;
  }));
  return true;
}

void FlightPanel::cancel() {
  if (cancel_flag_) cancel_flag_->store(true);
}

void FlightPanel::OnDone() {
  outcome_ = watcher_.result();
  process_->setEnabled(true);
  cancel_->setEnabled(false);
  progress_->setValue(1000);
  if (!outcome_.analysis) {
    ShowError(outcome_.error);
    Q_EMIT processingFinished(false);
    return;
  }
  Show(*outcome_.analysis);
  Q_EMIT processingFinished(true);
}

void FlightPanel::Show(const calibration::FlightAnalysis& a) {
  Fill(offsets_, OffsetTableRows(a), 6);  // the signals tied: the stream's tooltip
  Fill(biases_, BiasTableRows(a));
  Fill(reference_, ReferenceTableRows(a));
  DrawAlignedStreams(streams_, a);
  DrawWindBeforeAfter(wind_, a);
  DrawSpeedSpectra(spectra_, a);
  DrawWindProfile(speed_profile_, a, ProfileQuantity::kSpeed);
  DrawWindProfile(direction_profile_, a, ProfileQuantity::kDirection);
  const QString version = a.calibration.version == "file"
                              ? tr("from its file")
                              : tr("version %1").arg(QString::fromStdString(a.calibration.version));
  QString text = tr("flight %1 (%2), calibration of %3 %4: %5 samples at %6 Hz")
                     .arg(QString::fromStdString(a.config.flight_id),
                          QString::fromStdString(a.config.platform_name),
                          QString::fromStdString(a.calibration.probe_name), version)
                     .arg(a.before.size())
                     .arg(a.aligned.output_rate_hz);
  if (a.correction && a.correction->orbit_peak) {
    text += tr("; orbit peak %1 dB lower after the correction")
                .arg(a.correction->orbit_peak->drop_db, 0, 'f', 1);
  }
  // What the alignment and the correction warn about (issue 24), then the evidence's notes.
  std::vector<std::string> warnings = a.aligned.warnings;
  if (a.correction) {
    warnings.insert(warnings.end(), a.correction->warnings.begin(), a.correction->warnings.end());
  }
  for (const auto& w : warnings) text += tr("\nwarning: ") + QString::fromStdString(w);
  for (const auto& n : a.notes) text += QStringLiteral("\n") + QString::fromStdString(n);
  last_error_.clear();
  message_->setText(text);
}

void FlightPanel::ShowError(const QString& message) {
  last_error_ = message;
  message_->setText(ErrorHtml(message));
}

}  // namespace probecal::ui
