// The Flight panel: open a flight configuration; the flight is processed off the UI thread
// (load, align, wind, the bias correction of paper 000; progress bar, cooperative cancel), then
// the clock offsets with their uncertainties and the reference lag found, the aligned
// streams, the wind before and after the correction, the spectra, the wind speed and
// direction profiles of the loiter levels, the Delta-epsilon table with its uncertainties and the
// ground-reference comparison.
#pragma once

#include <QFutureWatcher>
#include <QWidget>

#include <atomic>
#include <memory>
#include <optional>

#include "probecal/calibration/flight_analysis.hpp"

class QCheckBox;
class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QTableWidget;

namespace probecal::ui {

class PlotView;

struct FlightOutcome {
  std::optional<calibration::FlightAnalysis> analysis;
  QString error;
};

class FlightPanel : public QWidget {
  Q_OBJECT

 public:
  explicit FlightPanel(QWidget* parent = nullptr);
  ~FlightPanel() override;

  void setStorePath(const QString& path);  // the library of flights that name a probe
  void setConfigPath(const QString& path);
  [[nodiscard]] QString configPath() const;
  bool startProcessing();
  void cancel();
  [[nodiscard]] bool busy() const { return watcher_.isRunning(); }
  [[nodiscard]] const FlightOutcome& outcome() const { return outcome_; }
  [[nodiscard]] QString lastError() const { return last_error_; }
  [[nodiscard]] QTableWidget* biasTable() const { return biases_; }
  [[nodiscard]] QTableWidget* offsetTable() const { return offsets_; }

 Q_SIGNALS:
  void processingFinished(bool ok);

 private:
  void OnDone();
  void Show(const calibration::FlightAnalysis& a);
  void ShowError(const QString& message);

  QString store_path_;
  QLineEdit* config_;
  QCheckBox* correct_;
  QPushButton* process_;
  QPushButton* cancel_;
  QProgressBar* progress_;
  QLabel* message_;
  QTableWidget* offsets_;
  QTableWidget* biases_;
  QTableWidget* reference_;
  PlotView* streams_;
  PlotView* wind_;
  PlotView* spectra_;
  PlotView* speed_profile_;
  PlotView* direction_profile_;
  QFutureWatcher<FlightOutcome> watcher_;
  std::shared_ptr<std::atomic<bool>> cancel_flag_;
  FlightOutcome outcome_;
  QString last_error_;
};

}  // namespace probecal::ui
