#include "probecal/ui/legend_placement.hpp"

#include <QVariant>

#include <algorithm>
#include <array>
#include <cmath>
#include <tuple>
#include <utility>

#include "probecal/ui/plot_view.hpp"

namespace probecal::ui {
namespace {

// Lays the plot out at `size` (the viewport a draw at that size would use), without drawing: a
// replot of a 20-minute flight's traces at each trial corner cost the report a second.
void LayOut(PlotView* plot, QSize size) { plot->layOutAt(size); }

// The legend's outer rectangle when placed in the axis rect's corner `alignment` at `size`.
QRectF LegendRect(PlotView* plot, Qt::Alignment alignment, QSize size) {
  plot->axisRect()->insetLayout()->setInsetAlignment(0, alignment);
  LayOut(plot, size);
  return plot->legend->outerRect();
}

// Plotted points and segment midpoints of the visible graphs inside `r` (pixels), and points
// along the visible error bars (profiles: bars of the spread around each level's mean).
int CountInside(PlotView* plot, const QRectF& r) {
  const QRectF near = r.adjusted(-3, -3, 3, 3);
  int n = 0;
  for (int g = 0; g < plot->graphCount(); ++g) {
    QCPGraph* graph = plot->graph(g);
    if (!graph->visible() || graph->data()->isEmpty()) continue;
    const bool lines = graph->lineStyle() != QCPGraph::lsNone;
    QPointF previous;
    bool have_previous = false;
    for (const QCPGraphData& d : *graph->data()) {
      if (!std::isfinite(d.key) || !std::isfinite(d.value)) {
        have_previous = false;
        continue;
      }
      const QPointF p = graph->coordsToPixels(d.key, d.value);  // either orientation
      if (near.contains(p)) ++n;
      if (lines && have_previous && near.contains((p + previous) / 2.0)) ++n;
      previous = p;
      have_previous = true;
    }
  }
  for (int k = 0; k < plot->plottableCount(); ++k) {
    auto* bars = qobject_cast<QCPErrorBars*>(plot->plottable(k));
    if (bars == nullptr || !bars->visible() || bars->dataPlottable() == nullptr) continue;
    QCPAbstractPlottable* owner = bars->dataPlottable();
    QCPPlottableInterface1D* points = owner->interface1D();
    if (points == nullptr) continue;
    const int count = std::min(bars->dataCount(), points->dataCount());
    for (int i = 0; i < count; ++i) {
      const double key = points->dataMainKey(i), value = points->dataMainValue(i);
      const QCPErrorBarsData& e = bars->data()->at(i);
      for (double f = -1.0; f <= 1.0; f += 0.25) {
        const double err = f < 0.0 ? e.errorMinus : e.errorPlus;
        const QPointF p = bars->errorType() == QCPErrorBars::etValueError
                              ? owner->coordsToPixels(key, value + f * err)
                              : owner->coordsToPixels(key + f * err, value);
        if (std::isfinite(p.x()) && std::isfinite(p.y()) && near.contains(p)) ++n;
      }
    }
  }
  return n;
}

constexpr std::array<Qt::Alignment, 4> kCorners = {
    Qt::AlignTop | Qt::AlignRight, Qt::AlignTop | Qt::AlignLeft, Qt::AlignBottom | Qt::AlignRight,
    Qt::AlignBottom | Qt::AlignLeft};

// The corner with the fewest points under the legend, and their count.
std::pair<Qt::Alignment, int> EmptiestCorner(PlotView* plot, QSize size) {
  std::pair<Qt::Alignment, int> best{kCorners[0], -1};
  for (Qt::Alignment a : kCorners) {
    const int n = CountInside(plot, LegendRect(plot, a, size));
    if (best.second < 0 || n < best.second) best = {a, n};
  }
  return best;
}

bool LegendIsInset(PlotView* plot) {
  return plot->legend != nullptr && plot->legend->visible() &&
         plot->axisRect()->insetLayout()->elementCount() > 0 &&
         plot->axisRect()->insetLayout()->elementAt(0) == plot->legend;
}

}  // namespace

void PlaceLegendClear(PlotView* plot, QSize size) {
  if (!LegendIsInset(plot)) return;
  plot->setProperty(kPlaceLegendProperty, true);
  QCPLayoutInset* inset = plot->axisRect()->insetLayout();
  inset->setInsetPlacement(0, QCPLayoutInset::ipBorderAligned);
  // A second placement (the report's size after the widget's) starts from the data's own range,
  // not from the room an earlier one made.
  QCPAxis* y = plot->yAxis;
  const QVariant made = plot->property("probecal_legend_room");
  if (made.isValid()) {
    const QList<QVariant> r = made.toList();
    if (r.size() == 3 && y->range().lower == r[0].toDouble() &&
        y->range().upper == r[2].toDouble()) {
      y->setRange(r[0].toDouble(), r[1].toDouble());
    }
    plot->setProperty("probecal_legend_room", QVariant());
  }
  auto [corner, count] = EmptiestCorner(plot, size);
  if (count > 0) {
    // Room above the data: the value axis grows by the band the legend takes at the top (its
    // inset margin, its height and a margin: the near tolerance and a marker's radius).
    const QRectF top = LegendRect(plot, Qt::AlignTop | Qt::AlignRight, size);
    const QRect area = plot->axisRect()->rect();
    const double share = (top.bottom() - area.top() + 8.0) / std::max(1, area.height());
    if (share < 0.6 && !y->rangeReversed() && y->scaleType() == QCPAxis::stLinear) {
      const QCPRange r = y->range();
      y->setRange(r.lower, r.lower + r.size() / (1.0 - share));
      plot->setProperty("probecal_legend_room",
                        QList<QVariant>{r.lower, r.upper, y->range().upper});
      std::tie(corner, count) = EmptiestCorner(plot, size);
    }
  }
  inset->setInsetAlignment(0, corner);
  LayOut(plot, size);
}

int PointsUnderLegend(PlotView* plot, QSize size) {
  if (!LegendIsInset(plot)) return 0;
  LayOut(plot, size);
  return CountInside(plot, plot->legend->outerRect());
}

}  // namespace probecal::ui
