#include "probecal/ui/live_trace_plot.hpp"

#include <algorithm>

namespace probecal::ui {
namespace {

const QColor kColours[] = {QColor(31, 119, 180), QColor(255, 127, 14),  QColor(44, 160, 44),
                           QColor(214, 39, 40),  QColor(148, 103, 189), QColor(0, 0, 0),
                           QColor(140, 86, 75),  QColor(227, 119, 194)};

}  // namespace

LiveTracePlot::LiveTracePlot(const QStringList& channels, QWidget* parent) : PlotView(parent) {
  for (int k = 0; k < channels.size(); ++k) {
    QCPGraph* g = addGraph();
    g->setName(channels[k]);
    g->setPen(QPen(kColours[k % std::size(kColours)], 1.0));
    g->setAdaptiveSampling(true);  // draws a few points per pixel column whatever the rate
  }
  xAxis->setLabel(tr("rig time (s)"));
  yAxis->setLabel(tr("pressure (Pa)"));
  // The legend in a row of its own above the axis rect: live traces fill every corner of it.
  legend->setVisible(true);
  plotLayout()->insertRow(0);
  plotLayout()->addElement(0, 0, legend);
  legend->setFillOrder(QCPLegend::foColumnsFirst);
  legend->setWrap(channels.size());
  plotLayout()->setRowStretchFactor(0, 0.001);
  setNotAntialiasedElements(QCP::aeAll);
  connect(&timer_, &QTimer::timeout, this, [this] { refresh(); });
  setRedrawInterval(33);
}

void LiveTracePlot::setWindowSeconds(double seconds) { window_s_ = std::max(seconds, 0.1); }

void LiveTracePlot::setRedrawInterval(int milliseconds) {
  if (milliseconds <= 0) {
    timer_.stop();
    return;
  }
  timer_.start(milliseconds);
}

void LiveTracePlot::append(std::span<const double> t,
                           const std::vector<std::span<const double>>& channels) {
  if (t.empty()) return;
  const int n = std::min<int>(graphCount(), static_cast<int>(channels.size()));
  QVector<QCPGraphData> points(static_cast<qsizetype>(t.size()));
  for (int k = 0; k < n; ++k) {
    const auto values = channels[static_cast<std::size_t>(k)];
    const std::size_t m = std::min(values.size(), t.size());
    points.resize(static_cast<qsizetype>(m));
    for (std::size_t i = 0; i < m; ++i) points[static_cast<qsizetype>(i)] = {t[i], values[i]};
    graph(k)->data()->add(points, /*alreadySorted=*/true);
  }
  stats_.received += t.size();
  latest_t_ = std::max(latest_t_, t.back());
  // Drop what left the window (same times in every graph, so the first graph counts).
  if (graphCount() > 0) {
    const int before = graph(0)->data()->size();
    for (int k = 0; k < graphCount(); ++k) graph(k)->data()->removeBefore(latest_t_ - window_s_);
    stats_.expired += static_cast<std::uint64_t>(before - graph(0)->data()->size());
    stats_.in_window = static_cast<std::uint64_t>(graph(0)->data()->size());
  }
  dirty_ = true;
}

void LiveTracePlot::clear() {
  for (int k = 0; k < graphCount(); ++k) graph(k)->data()->clear();
  stats_ = {};
  frame_ms_sum_ = 0.0;
  latest_t_ = 0.0;
  dirty_ = true;
}

bool LiveTracePlot::refresh() {
  if (!dirty_) return false;
  dirty_ = false;
  QElapsedTimer watch;
  watch.start();
  xAxis->setRange(latest_t_ - window_s_, latest_t_);
  bool first = true;
  for (int k = 0; k < graphCount(); ++k) {
    bool found = false;
    const QCPRange r = graph(k)->data()->valueRange(found);
    if (!found) continue;
    yAxis->setRange(first ? r
                          : QCPRange(std::min(r.lower, yAxis->range().lower),
                                     std::max(r.upper, yAxis->range().upper)));
    first = false;
  }
  if (!first) yAxis->scaleRange(1.1, yAxis->range().center());
  replot(QCustomPlot::rpImmediateRefresh);
  const double ms = static_cast<double>(watch.nsecsElapsed()) / 1e6;
  ++stats_.frames;
  stats_.last_frame_ms = ms;
  stats_.max_frame_ms = std::max(stats_.max_frame_ms, ms);
  frame_ms_sum_ += ms;
  stats_.mean_frame_ms = frame_ms_sum_ / stats_.frames;
  return true;
}

}  // namespace probecal::ui
