// The Fit panel: the coefficient definition, surface method and order of a fit of the probe's
// complete sweeps; the fit runs off the UI thread (cancellable); the validation table on points
// the fit never saw, the gate verdict, the fitted alpha/beta surfaces over the coefficient plane
// and the alpha/beta error maps over the angle plane;
// "Accept" stores the fit as the probe's next calibration version.
#pragma once

#include <QFutureWatcher>
#include <QWidget>

#include <atomic>
#include <memory>
#include <optional>

#include "probecal/calibration/fit.hpp"
#include "probecal/calibration/library_fit.hpp"

class QComboBox;
class QLabel;
class QPushButton;
class QSpinBox;
class QTableWidget;

namespace probecal::ui {

class PlotView;

struct FitOutcome {
  std::optional<calibration::LibraryFitInput> input;
  std::optional<calibration::FitResult> fit;
  QString error;  // empty when the fit ran
};

class FitPanel : public QWidget {
  Q_OBJECT

 public:
  explicit FitPanel(QWidget* parent = nullptr);
  ~FitPanel() override;

  void setStorePath(const QString& path);
  void setProbeName(const QString& name);
  [[nodiscard]] calibration::FitOptions options() const;
  // Starts the fit in the background; false (with the reason shown) when it cannot start.
  bool startFit();
  void cancelFit();
  // Stores the last fit as the probe's next version; false when there is none or its gate failed.
  bool acceptFit();

  [[nodiscard]] bool busy() const { return watcher_.isRunning(); }
  [[nodiscard]] const FitOutcome& outcome() const { return outcome_; }
  [[nodiscard]] int storedVersion() const { return stored_version_; }
  [[nodiscard]] QString lastError() const { return last_error_; }
  [[nodiscard]] PlotView* alphaErrorMap() const { return alpha_map_; }
  [[nodiscard]] PlotView* betaErrorMap() const { return beta_map_; }

 Q_SIGNALS:
  void fitFinished(bool ok);
  void calibrationStored(const QString& probe, int version);

 private:
  void OnFitDone();
  void ShowValidation(const calibration::FitResult& fit);
  void ShowError(const QString& message);

  QString store_path_;
  QComboBox* probe_;
  QComboBox* definition_;
  QComboBox* method_;
  QSpinBox* order_;
  QPushButton* fit_;
  QPushButton* cancel_;
  QPushButton* accept_;
  QLabel* message_;
  QTableWidget* table_;
  PlotView* alpha_surface_;
  PlotView* beta_surface_;
  PlotView* alpha_map_;
  PlotView* beta_map_;
  QFutureWatcher<FitOutcome> watcher_;
  std::shared_ptr<std::atomic<bool>> cancel_flag_;
  FitOutcome outcome_;
  int stored_version_ = 0;
  QString last_error_;
};

}  // namespace probecal::ui
