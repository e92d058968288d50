// The Sweep panel: the plan editor with a preview of the grid, its duration and travel; start,
// pause, resume, abort, and resume of an interrupted sweep; live traces of the five hole
// pressures and the tunnel q, the Cp_pitch-Cp_yaw "spider" filling in point by point, the grid
// map of progress, a progress bar with the rig-clock ETA. The sweep itself runs on the rig's
// device thread (RigSession); this panel only reacts to its queued signals.
#pragma once

#include <QWidget>

#include <optional>

#include "probecal/calibration/sweep_plan.hpp"
#include "probecal/ui/rig_controller.hpp"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QSpinBox;

namespace probecal::ui {

class LiveTracePlot;
class PlotView;

class SweepPanel : public QWidget {
  Q_OBJECT

 public:
  enum class State { kIdle, kRunning, kPaused, kFinished };

  SweepPanel(RigController* rig, QWidget* parent = nullptr);

  void setStorePath(const QString& path);
  void setProbeName(const QString& name);
  [[nodiscard]] QString probeName() const;
  void setPlan(const calibration::SweepPlan& plan);
  [[nodiscard]] calibration::SweepPlan plan() const;  // the editor's plan
  // The Start button: a new sweep of the probe (added to the library if new).
  bool startSweep();
  // Resumes the interrupted sweep `id` of the library.
  bool resumeSweep(qint64 id);

  [[nodiscard]] State state() const { return state_; }
  [[nodiscard]] int pointsReceived() const { return points_received_; }
  [[nodiscard]] qint64 sweepId() const { return sweep_id_; }
  [[nodiscard]] QString lastError() const { return last_error_; }
  [[nodiscard]] LiveTracePlot* pressurePlot() const { return pressures_; }
  [[nodiscard]] PlotView* spiderPlot() const { return spider_; }
  [[nodiscard]] PlotView* gridPlot() const { return grid_; }

 Q_SIGNALS:
  void sweepFinished(qint64 sweep_id, bool complete);

 private:
  QWidget* BuildPlanEditor();
  void UpdatePreview();
  void RefreshInterrupted();
  void OnSweepEvent(const probecal::ui::SweepEventData& event);
  void OnSamples(const probecal::ui::SampleBatch& samples);
  void OnFinished(qint64 sweep_id, const probecal::calibration::SweepRunSummary& summary);
  void SetState(State state);
  void ShowError(const QString& message);
  // sweep_panel_plots.cpp
  void SetupPlots();
  void ShowPlannedGrid(const std::vector<calibration::PlannedPoint>& points);
  void AddMeasuredPoint(const calibration::SweepPoint& point);

  RigController* rig_;
  QString store_path_;
  calibration::SweepPlan base_plan_;  // fields the editor does not show come from here
  QComboBox* probe_;
  QDoubleSpinBox* pitch_from_;
  QDoubleSpinBox* pitch_to_;
  QDoubleSpinBox* pitch_step_;
  QDoubleSpinBox* yaw_from_;
  QDoubleSpinBox* yaw_to_;
  QDoubleSpinBox* yaw_step_;
  QDoubleSpinBox* settle_;
  QDoubleSpinBox* dwell_;
  QComboBox* order_;
  QSpinBox* reference_every_;
  QLabel* preview_;
  QPushButton* start_;
  QPushButton* pause_;
  QPushButton* resume_;
  QPushButton* abort_;
  QComboBox* interrupted_;
  QPushButton* resume_interrupted_;
  QProgressBar* progress_;
  QLabel* stage_;
  QLabel* message_;
  LiveTracePlot* pressures_;
  PlotView* spider_;
  PlotView* grid_;
  State state_ = State::kIdle;
  int points_received_ = 0;
  qint64 sweep_id_ = 0;
  QString last_error_;
};

}  // namespace probecal::ui
