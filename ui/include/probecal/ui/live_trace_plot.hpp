// Live time traces of a few channels (the five hole pressures and the tunnel q of a sweep):
// samples are appended as they arrive (UI thread, in time order), the last `window` seconds are
// kept, and the plot is redrawn by a timer (30 Hz) only when something new came, so the cost of
// drawing does not grow with the sample rate. Counters prove that nothing is dropped: every
// sample appended is in the graphs until it leaves the time window.
#pragma once

#include <QElapsedTimer>
#include <QStringList>
#include <QTimer>

#include <cstdint>
#include <span>
#include <vector>

#include "probecal/ui/plot_view.hpp"

namespace probecal::ui {

struct LiveTraceStats {
  std::uint64_t received = 0;   // samples appended, per channel
  std::uint64_t in_window = 0;  // samples in the graphs now, per channel (all channels equal)
  std::uint64_t expired = 0;    // samples that left the time window
  int frames = 0;               // redraws
  double last_frame_ms = 0.0;   // drawing time of the last redraw
  double max_frame_ms = 0.0;
  double mean_frame_ms = 0.0;
};

class LiveTracePlot : public PlotView {
  Q_OBJECT

 public:
  explicit LiveTracePlot(const QStringList& channels, QWidget* parent = nullptr);

  void setWindowSeconds(double seconds);
  void setRedrawInterval(int milliseconds);  // 0: no timer (the caller calls refresh())
  // t: sample times (s); channels[k][i] the value of channel k at t[i]; all spans as long as t.
  void append(std::span<const double> t, const std::vector<std::span<const double>>& channels);
  void clear();
  // Redraws now if anything arrived since the last redraw; returns whether it drew.
  bool refresh();
  [[nodiscard]] const LiveTraceStats& stats() const { return stats_; }

 private:
  double window_s_ = 20.0;
  double latest_t_ = 0.0;
  bool dirty_ = false;
  double frame_ms_sum_ = 0.0;
  QTimer timer_;
  LiveTraceStats stats_;
};

}  // namespace probecal::ui
