#include "probecal/ui/probe_library_panel.hpp"

#include <QFileDialog>
#include <QFileInfo>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSplitter>
#include <QTableWidget>
#include <QVBoxLayout>

#include <cmath>

#include "probecal/calibration/calibration_compare.hpp"
#include "probecal/calibration/calibration_csv.hpp"
#include "probecal/calibration/calibration_file.hpp"
#include "probecal/calibration/calibration_mat.hpp"
#include "probecal/calibration/pcf_import.hpp"
#include "probecal/calibration/pcf_reader.hpp"
#include "probecal/calibration/probe_store.hpp"
#include "probecal/core/file_io.hpp"
#include "probecal/ui/calibration_plots.hpp"
#include "probecal/ui/plot_view.hpp"
#include "widget_support.hpp"

namespace probecal::ui {
namespace {

QString Str(const std::string& s) { return QString::fromStdString(s); }
QString Num(double v, int digits) {
  return std::isfinite(v) ? QString::number(v, 'f', digits) : QStringLiteral("-");
}

QTableWidget* NewTable(QWidget* parent, const QStringList& header) {
  auto* t = new QTableWidget(0, static_cast<int>(header.size()), parent);
  t->setHorizontalHeaderLabels(header);
  t->setSelectionBehavior(QAbstractItemView::SelectRows);
  t->setSelectionMode(QAbstractItemView::ExtendedSelection);
  t->setEditTriggers(QAbstractItemView::NoEditTriggers);
  t->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  t->horizontalHeader()->setStretchLastSection(true);
  t->verticalHeader()->setVisible(false);
  return t;
}

Result<calibration::CalibrationDocument> LoadVersion(calibration::ProbeStore& store,
                                                     const std::string& probe, int version) {
  auto p = store.FindProbe(probe);
  if (!p) return std::unexpected(p.error());
  auto r = store.GetCalibration(p->id, version);
  if (!r) return std::unexpected(r.error());
  return calibration::ParseCalibrationJson(
      r->document_json, "probe " + probe + " version " + std::to_string(version));
}

}  // namespace

ProbeLibraryPanel::ProbeLibraryPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QHBoxLayout(this);
  auto* left = new QVBoxLayout;
  probes_ = NewTable(this, {tr("probe"), tr("serial"), tr("versions"), tr("created")});
  probes_->setObjectName(QStringLiteral("probes"));
  probes_->setSelectionMode(QAbstractItemView::SingleSelection);
  left->addWidget(new QLabel(tr("Probes"), this));
  left->addWidget(probes_, 1);
  auto* add_row = new QHBoxLayout;
  new_name_ = new QLineEdit(this);
  new_name_->setPlaceholderText(tr("name (e.g. Spock)"));
  new_serial_ = new QLineEdit(this);
  new_serial_->setPlaceholderText(tr("serial"));
  auto* add = new QPushButton(tr("Add probe"), this);
  add_row->addWidget(new_name_);
  add_row->addWidget(new_serial_);
  add_row->addWidget(add);
  left->addLayout(add_row);
  auto* import = new QPushButton(tr("Import PCF files..."), this);
  left->addWidget(import);
  layout->addLayout(left, 1);

  auto* middle = new QVBoxLayout;
  versions_ = NewTable(this, {tr("version"), tr("method"), tr("coefficients"), tr("alpha RMSE"),
                              tr("beta RMSE"), tr("q RMSE %"), tr("sweeps"), tr("created")});
  versions_->setObjectName(QStringLiteral("versions"));
  middle->addWidget(new QLabel(tr("Calibration versions (validation on held-out points)"), this));
  middle->addWidget(versions_, 1);
  auto* buttons = new QGridLayout;
  auto* compare = new QPushButton(tr("Compare two selected"), this);
  auto* export_json = new QPushButton(tr("Export JSON..."), this);
  auto* export_csv = new QPushButton(tr("Export CSV..."), this);
  auto* export_mat = new QPushButton(tr("Export .mat..."), this);
  buttons->addWidget(compare, 0, 0);
  buttons->addWidget(export_json, 0, 1);
  buttons->addWidget(export_csv, 0, 2);
  buttons->addWidget(export_mat, 0, 3);
  middle->addLayout(buttons);
  details_ = new QLabel(this);
  details_->setWordWrap(true);
  details_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  middle->addWidget(details_);
  message_ = new QLabel(this);
  message_->setWordWrap(true);
  middle->addWidget(message_);
  layout->addLayout(middle, 2);
  compare_plot_ = new PlotView(this);
  compare_plot_->setPlaceholder(tr("compare two versions to see their difference map"));
  layout->addWidget(compare_plot_, 1);

  connect(probes_, &QTableWidget::itemSelectionChanged, this, &ProbeLibraryPanel::ShowVersions);
  connect(versions_, &QTableWidget::itemSelectionChanged, this, &ProbeLibraryPanel::ShowDetails);
  connect(add, &QPushButton::clicked, this, [this] {
    if (auto ok = addProbe(new_name_->text(), new_serial_->text()); !ok) {
      ShowMessage(Str(ok.error().ToString()), true);
    }
  });
  connect(import, &QPushButton::clicked, this, [this] {
    const QStringList files =
        OpenFileNames(this, tr("Aeroprobe calibration files"), tr("PCF (*.csv *.pcf *.txt)"));
    for (const QString& f : files) {
      if (auto ok = importPcf(f); !ok) return ShowMessage(Str(ok.error().ToString()), true);
    }
  });
  connect(compare, &QPushButton::clicked, this, [this] {
    QList<int> rows;
    for (const auto& r : versions_->selectionModel()->selectedRows()) rows << r.row();
    if (rows.size() != 2) return ShowMessage(tr("select two versions to compare"), true);
    const int a = versions_->item(rows[0], 0)->text().toInt();
    const int b = versions_->item(rows[1], 0)->text().toInt();
    if (auto ok = compareVersions(std::min(a, b), std::max(a, b)); !ok) {
      ShowMessage(Str(ok.error().ToString()), true);
    }
  });
  const struct {
    QPushButton* button;
    const char* filter;
  } exports[] = {{export_json, "Calibration (*.json)"},
                 {export_csv, "Calibration CSV (*.csv)"},
                 {export_mat, "MATLAB (*.mat)"}};
  for (const auto& e : exports) {
    const QString filter = tr(e.filter);
    connect(e.button, &QPushButton::clicked, this, [this, filter] {
      const auto v = selectedVersion();
      if (!v) return ShowMessage(tr("select a version to export"), true);
      const QString path = SaveFileName(this, tr("Export"), filter);
      if (path.isEmpty()) return;
      if (auto ok = exportVersion(*v, path); !ok) ShowMessage(Str(ok.error().ToString()), true);
    });
  }
}

void ProbeLibraryPanel::setStorePath(const QString& path) {
  store_path_ = path;
  refresh();
}

void ProbeLibraryPanel::refresh() {
  const QString current = selectedProbe();
  probes_->setRowCount(0);
  auto store = calibration::ProbeStore::Open(store_path_.toStdString());
  if (!store) return ShowMessage(Str(store.error().ToString()), true);
  auto probes = store->ListProbes();
  if (!probes) return ShowMessage(Str(probes.error().ToString()), true);
  for (const auto& p : *probes) {
    const int row = probes_->rowCount();
    probes_->insertRow(row);
    const auto versions = store->ListCalibrations(p.id);
    const QStringList cells{Str(p.name), Str(p.serial),
                            QString::number(versions ? versions->size() : 0), Str(p.created_utc)};
    for (int c = 0; c < cells.size(); ++c) probes_->setItem(row, c, new QTableWidgetItem(cells[c]));
  }
  WidenToContents(probes_);
  if (!current.isEmpty()) selectProbe(current);
  if (probes_->currentRow() < 0 && probes_->rowCount() > 0) probes_->selectRow(0);
}

void ProbeLibraryPanel::selectProbe(const QString& name) {
  for (int r = 0; r < probes_->rowCount(); ++r) {
    if (probes_->item(r, 0)->text() == name) {
      probes_->selectRow(r);
      return;
    }
  }
}

QString ProbeLibraryPanel::selectedProbe() const {
  const int r = probes_->currentRow();
  return r >= 0 && probes_->item(r, 0) != nullptr ? probes_->item(r, 0)->text() : QString();
}

std::optional<int> ProbeLibraryPanel::selectedVersion() const {
  const int r = versions_->currentRow();
  if (r < 0 || versions_->item(r, 0) == nullptr) return std::nullopt;
  return versions_->item(r, 0)->text().toInt();
}

int ProbeLibraryPanel::versionCount() const { return versions_->rowCount(); }

QString ProbeLibraryPanel::details() const { return details_->text(); }

void ProbeLibraryPanel::ShowVersions() {
  versions_->setRowCount(0);
  details_->clear();
  const std::string probe = selectedProbe().toStdString();
  if (probe.empty()) return;
  auto store = calibration::ProbeStore::Open(store_path_.toStdString());
  if (!store) return ShowMessage(Str(store.error().ToString()), true);
  auto p = store->FindProbe(probe);
  if (!p) return;
  auto versions = store->ListCalibrations(p->id);
  if (!versions) return ShowMessage(Str(versions.error().ToString()), true);
  for (const auto& v : *versions) {
    auto doc = calibration::ParseCalibrationJson(v.document_json, "version");
    const ValidationReport* val = doc && doc->validation ? &*doc->validation : nullptr;
    QStringList sweeps;
    for (auto id : v.sweep_ids) sweeps << QString::number(id);
    const QStringList cells{QString::number(v.version),
                            Str(v.method),
                            Str(v.definition),
                            val ? Num(val->alpha_deg.rmse, 4) : QStringLiteral("-"),
                            val ? Num(val->beta_deg.rmse, 4) : QStringLiteral("-"),
                            val ? Num(100 * val->q_rel.rmse, 3) : QStringLiteral("-"),
                            sweeps.join(QLatin1Char(',')),
                            Str(v.created_utc)};
    const int row = versions_->rowCount();
    versions_->insertRow(row);
    for (int c = 0; c < cells.size(); ++c)
      versions_->setItem(row, c, new QTableWidgetItem(cells[c]));
  }
  WidenToContents(versions_);
  if (versions_->rowCount() > 0) versions_->selectRow(versions_->rowCount() - 1);
}

void ProbeLibraryPanel::ShowDetails() {
  const auto v = selectedVersion();
  if (!v) return;
  auto store = calibration::ProbeStore::Open(store_path_.toStdString());
  if (!store) return;
  auto doc = LoadVersion(*store, selectedProbe().toStdString(), *v);
  if (!doc) return ShowMessage(Str(doc.error().ToString()), true);
  QString text = tr("<b>%1 version %2</b>: %3 speed(s), created %4 by %5<br>")
                     .arg(selectedProbe())
                     .arg(*v)
                     .arg(doc->calibration.speeds.size())
                     .arg(Str(doc->provenance.created_utc), Str(doc->provenance.software));
  for (const auto& s : doc->calibration.speeds) {
    const auto& c = s.conditions;
    text += tr("Mach %1: q %2 Pa, T %3 K, p %4 kPa, %5 fit points, cone up to %6 deg<br>")
                .arg(Num(c.mach, 4), Num(c.dynamic_pressure_pa, 1), Num(c.temperature_k, 1),
                     Num(c.static_pressure_pa / 1000, 2))
                .arg(s.n_fit)
                .arg(Num(s.max_cone_deg, 1));
  }
  if (doc->validation) {
    const auto& val = *doc->validation;
    text +=
        tr("validation on %1 held-out points: alpha RMSE %2 deg (max %3), beta %4 deg (max %5), "
           "q %6 %")
            .arg(val.n_points)
            .arg(Num(val.alpha_deg.rmse, 4), Num(val.alpha_deg.max_abs, 4),
                 Num(val.beta_deg.rmse, 4), Num(val.beta_deg.max_abs, 4),
                 Num(100 * val.q_rel.rmse, 3));
  }
  details_->setText(text);
}

void ProbeLibraryPanel::ShowMessage(const QString& text, bool error) {
  message_->setText(error ? ErrorHtml(text) : text.toHtmlEscaped());
}

Status ProbeLibraryPanel::addProbe(const QString& name, const QString& serial) {
  const std::string n = name.trimmed().toStdString();
  if (n.empty()) return MakeError(ErrorCode::kInvalidArgument, "a probe needs a name");
  auto store = calibration::ProbeStore::Open(store_path_.toStdString());
  if (!store) return std::unexpected(store.error());
  calibration::ProbeRecord r;
  r.name = n;
  r.serial = serial.trimmed().toStdString();
  auto added = store->AddProbe(r);
  if (!added) return std::unexpected(added.error());
  refresh();
  selectProbe(name.trimmed());
  ShowMessage(tr("probe %1 added").arg(name.trimmed()), false);
  Q_EMIT libraryChanged();
  return {};
}

Status ProbeLibraryPanel::exportVersion(int version, const QString& path) {
  auto store = calibration::ProbeStore::Open(store_path_.toStdString());
  if (!store) return std::unexpected(store.error());
  auto doc = LoadVersion(*store, selectedProbe().toStdString(), version);
  if (!doc) return std::unexpected(doc.error());
  const QString suffix = QFileInfo(path).suffix().toLower();
  const std::string p = path.toStdString();
  Status ok;
  if (suffix == QStringLiteral("json")) {
    ok = WriteFileAtomically(p, calibration::WriteCalibrationJson(*doc));
  } else if (suffix == QStringLiteral("csv")) {
    ok = calibration::WriteCalibrationCsvFile(*doc, p);
  } else if (suffix == QStringLiteral("mat")) {
    ok = calibration::WriteCalibrationMat(*doc, p);
  } else {
    return MakeError(ErrorCode::kInvalidArgument, p + ": export as .json, .csv or .mat");
  }
  if (!ok) return ok;
  ShowMessage(tr("%1 version %2 exported to %3").arg(selectedProbe()).arg(version).arg(path),
              false);
  return {};
}

Status ProbeLibraryPanel::importPcf(const QString& path) {
  const std::string probe = selectedProbe().toStdString();
  if (probe.empty()) return MakeError(ErrorCode::kInvalidArgument, "select a probe to import into");
  auto file = calibration::ReadPcfFile(path.toStdString());
  if (!file) return std::unexpected(file.error());
  auto source = calibration::DescribeSourceFile(path.toStdString());
  if (!source) return std::unexpected(source.error());
  auto store = calibration::ProbeStore::Open(store_path_.toStdString());
  if (!store) return std::unexpected(store.error());
  auto p = store->FindProbe(probe);
  if (!p) return std::unexpected(p.error());
  auto sweep = calibration::ImportPcfAsSweep(*store, p->id, *file, *source);
  if (!sweep) return std::unexpected(sweep.error());
  ShowMessage(tr("%1 imported as sweep %2 of %3").arg(path).arg(sweep->id).arg(selectedProbe()),
              false);
  Q_EMIT libraryChanged();
  return {};
}

Status ProbeLibraryPanel::compareVersions(int a, int b) {
  auto store = calibration::ProbeStore::Open(store_path_.toStdString());
  if (!store) return std::unexpected(store.error());
  const std::string probe = selectedProbe().toStdString();
  auto da = LoadVersion(*store, probe, a);
  if (!da) return std::unexpected(da.error());
  auto db = LoadVersion(*store, probe, b);
  if (!db) return std::unexpected(db.error());
  auto report = calibration::CompareCalibrations(da->calibration, db->calibration);
  if (!report) return std::unexpected(report.error());
  const auto& r = *report;
  DrawVersionDifference(compare_plot_, r, tr("alpha v%1 - v%2 (deg)").arg(b).arg(a));
  ShowMessage(
      tr("v%1 - v%2 over %3 points within %4 deg: alpha RMSE %5 (max %6) deg, beta RMSE "
         "%7 (max %8) deg, q RMSE %9 %")
          .arg(b)
          .arg(a)
          .arg(r.points.size())
          .arg(Num(r.max_cone_deg, 1), Num(r.alpha_deg.rmse, 4), Num(r.alpha_deg.max_abs, 4),
               Num(r.beta_deg.rmse, 4), Num(r.beta_deg.max_abs, 4), Num(100 * r.q_rel.rmse, 3)),
      false);
  return {};
}

}  // namespace probecal::ui
