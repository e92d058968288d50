// The Probe library panel: the probes (Kirk, Spock, ...) with their calibration versions, each
// with its conditions and validation; compare two versions (differences over the coefficient
// plane); export a version for the flight pipeline (JSON, CSV, MATLAB .mat); import Aeroprobe
// PCF files as sweeps of a probe; add a probe. Works on the library file directly (its own
// short-lived connections), never on the rig.
#pragma once

#include <QWidget>

#include <optional>

#include "probecal/core/error.hpp"

class QLabel;
class QLineEdit;
class QPushButton;
class QTableWidget;

namespace probecal::ui {

class PlotView;

class ProbeLibraryPanel : public QWidget {
  Q_OBJECT

 public:
  explicit ProbeLibraryPanel(QWidget* parent = nullptr);

  void setStorePath(const QString& path);
  void refresh();
  // The probe and version shown (selected rows).
  void selectProbe(const QString& name);
  [[nodiscard]] QString selectedProbe() const;
  [[nodiscard]] std::optional<int> selectedVersion() const;
  [[nodiscard]] int versionCount() const;

  Status addProbe(const QString& name, const QString& serial);
  // Export of `version` of the selected probe; the format by the suffix (.json, .csv, .mat).
  Status exportVersion(int version, const QString& path);
  // Imports an Aeroprobe PCF file as a sweep of the selected probe.
  Status importPcf(const QString& path);
  // Compares two versions of the selected probe; the summary goes to the panel and the plot.
  Status compareVersions(int a, int b);
  [[nodiscard]] QString details() const;
  [[nodiscard]] PlotView* comparePlot() const { return compare_plot_; }

 Q_SIGNALS:
  void libraryChanged();

 private:
  void ShowVersions();
  void ShowDetails();
  void ShowMessage(const QString& text, bool error);

  QString store_path_;
  QTableWidget* probes_;
  QTableWidget* versions_;
  QLineEdit* new_name_;
  QLineEdit* new_serial_;
  QLabel* details_;
  QLabel* message_;
  PlotView* compare_plot_;
};

}  // namespace probecal::ui
