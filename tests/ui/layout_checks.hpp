// Layout checks of the workstation's plots and tables (issue 20), from QCustomPlot's own geometry
// and the tables' font metrics: no legend over a plotted point or segment, every point and error
// bar inside its axis rect, axis labels that fit, an empty plot showing its placeholder, no table
// text elided, no horizontal scroll bar. Each returns what is wrong, named, for QVERIFY2.
#pragma once

#include <QAbstractScrollArea>
#include <QCoreApplication>
#include <QFontMetrics>
#include <QScrollBar>
#include <QTabWidget>
#include <QTableWidget>

#include <cmath>

#include "probecal/ui/legend_placement.hpp"
#include "probecal/ui/main_window.hpp"
#include "probecal/ui/plot_view.hpp"

namespace probecal::ui_test {

using namespace probecal;

// Points (and error-bar ends) of the visible graphs outside the axis rect, in pixels. A marker
// (a graph drawn as points) must sit wholly inside, not cut by the frame; a trace may touch it.
inline int PointsOutsideAxisRect(ui::PlotView* plot) {
  const QRectF rect = QRectF(plot->axisRect()->rect());
  const QRectF area = rect.adjusted(-1.5, -1.5, 1.5, 1.5);
  int outside = 0;
  const auto check = [&](const QPointF& p) {
    if (std::isfinite(p.x()) && std::isfinite(p.y()) && !area.contains(p)) ++outside;
  };
  for (int g = 0; g < plot->graphCount(); ++g) {
    QCPGraph* graph = plot->graph(g);
    if (!graph->visible()) continue;
    const double r = graph->lineStyle() == QCPGraph::lsNone
                         ? 0.5 * graph->scatterStyle().size() - 0.5  // the marker's radius
                         : -1.5;
    const QRectF inside = rect.adjusted(r, r, -r, -r);
    for (const QCPGraphData& d : *graph->data()) {
      const QPointF p = graph->coordsToPixels(d.key, d.value);
      if (std::isfinite(p.x()) && std::isfinite(p.y()) && !inside.contains(p)) ++outside;
    }
  }
  for (int k = 0; k < plot->plottableCount(); ++k) {
    auto* bars = qobject_cast<QCPErrorBars*>(plot->plottable(k));
    if (bars == nullptr || bars->dataPlottable() == nullptr) continue;
    QCPPlottableInterface1D* points = bars->dataPlottable()->interface1D();
    for (int i = 0; i < std::min(bars->dataCount(), points->dataCount()); ++i) {
      const QCPErrorBarsData& e = bars->data()->at(i);
      const double key = points->dataMainKey(i), value = points->dataMainValue(i);
      check(bars->dataPlottable()->coordsToPixels(key, value - e.errorMinus));
      check(bars->dataPlottable()->coordsToPixels(key, value + e.errorPlus));
    }
  }
  return outside;
}

// What is wrong with one plot as drawn at its size.
inline QStringList PlotProblems(ui::PlotView* plot, const QString& where) {
  QStringList out;
  const QSize size = plot->size();
  plot->layOutAt(size);
  if (plot->isEmpty()) {
    if (!plot->showsPlaceholder()) out << where + QStringLiteral(": empty axes, no placeholder");
    return out;
  }
  if (const int n = ui::PointsUnderLegend(plot, size); n > 0) {
    out << QStringLiteral("%1: %2 points under the legend").arg(where).arg(n);
  }
  plot->layOutAt(size);
  if (const int n = PointsOutsideAxisRect(plot); n > 0) {
    out << QStringLiteral("%1: %2 points outside the axis rect").arg(where).arg(n);
  }
  // Axis labels longer than their side of the plot are cut off at its edges.
  for (QCPAxis* axis : {plot->xAxis, plot->yAxis}) {
    const int room = axis == plot->xAxis ? size.width() : size.height();
    if (QFontMetrics(axis->labelFont()).horizontalAdvance(axis->label()) > room - 8) {
      out << QStringLiteral("%1: axis label '%2' cut off").arg(where, axis->label());
    }
  }
  return out;
}

// What is wrong with one table as shown: a horizontal scroll bar, a header or cell text wider than
// its column (what Qt would elide).
inline QStringList TableProblems(QTableWidget* table, const QString& where) {
  QStringList out;
  if (table->horizontalScrollBar()->isVisible()) {
    out << where + QStringLiteral(": horizontal scroll bar");
  }
  const QFontMetrics header(table->horizontalHeader()->font()), cell(table->font());
  for (int c = 0; c < table->columnCount(); ++c) {
    const int width = table->columnWidth(c);
    if (const QTableWidgetItem* h = table->horizontalHeaderItem(c);
        h != nullptr && header.horizontalAdvance(h->text()) + 6 > width) {
      out << QStringLiteral("%1: header '%2' elided").arg(where, h->text());
    }
    for (int r = 0; r < table->rowCount(); ++r) {
      const QTableWidgetItem* item = table->item(r, c);
      if (item != nullptr && cell.horizontalAdvance(item->text()) + 6 > width) {
        out << QStringLiteral("%1: cell '%2' elided").arg(where, item->text());
      }
    }
  }
  return out;
}

// Every visible plot and table of every tab of the window.
inline QStringList WindowProblems(ui::MainWindow& w) {
  QStringList out;
  for (int t = 0; t < w.tabs()->count(); ++t) {
    w.tabs()->setCurrentIndex(t);
    QCoreApplication::processEvents();
    const QString tab = w.tabs()->tabText(t);
    QWidget* page = w.tabs()->widget(t);
    int k = 0;
    for (ui::PlotView* plot : page->findChildren<ui::PlotView*>()) {
      if (plot->isVisible())
        out << PlotProblems(plot, QStringLiteral("%1 plot %2").arg(tab).arg(k++));
    }
    for (QTableWidget* table : page->findChildren<QTableWidget*>()) {
      if (table->isVisible())
        out << TableProblems(table, tab + QStringLiteral(" ") + table->objectName());
    }
    // Lists, text views and the rest: no horizontal scrolling either (tables named above).
    for (QAbstractScrollArea* area : page->findChildren<QAbstractScrollArea*>()) {
      if (area->isVisible() && qobject_cast<QTableWidget*>(area) == nullptr &&
          qobject_cast<QCustomPlot*>(area) == nullptr && area->horizontalScrollBar()->isVisible()) {
        out << QStringLiteral("%1 %2 (%3): horizontal scroll bar")
                   .arg(tab, area->objectName(),
                        QString::fromLatin1(area->metaObject()->className()));
      }
    }
  }
  return out;
}

}  // namespace probecal::ui_test
