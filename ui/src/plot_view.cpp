#include "probecal/ui/plot_view.hpp"

#include "probecal/ui/legend_placement.hpp"

#include <QContextMenuEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QMenu>
#include <QResizeEvent>
#include <QSettings>

namespace probecal::ui {
namespace {

QString LastFolder() { return QSettings().value(QStringLiteral("folders/last")).toString(); }

void RememberFolder(const QString& file) {
  if (!file.isEmpty()) {
    QSettings().setValue(QStringLiteral("folders/last"), QFileInfo(file).absolutePath());
  }
}

}  // namespace

QString OpenFileName(QWidget* parent, const QString& caption, const QString& filter) {
  const QString path = QFileDialog::getOpenFileName(parent, caption, LastFolder(), filter);
  RememberFolder(path);
  return path;
}

QStringList OpenFileNames(QWidget* parent, const QString& caption, const QString& filter) {
  const QStringList paths = QFileDialog::getOpenFileNames(parent, caption, LastFolder(), filter);
  if (!paths.isEmpty()) RememberFolder(paths.front());
  return paths;
}

QString SaveFileName(QWidget* parent, const QString& caption, const QString& filter) {
  const QString path = QFileDialog::getSaveFileName(parent, caption, LastFolder(), filter);
  RememberFolder(path);
  return path;
}

PlotView::PlotView(QWidget* parent) : QCustomPlot(parent) {
  setInteractions(QCP::iRangeDrag | QCP::iRangeZoom);
  setMinimumSize(240, 180);
  legend->setFont(QFont(font().family(), 8));
}

Status PlotView::exportTo(const QString& path, int width, int height) {
  const QString suffix = QFileInfo(path).suffix().toLower();
  bool ok = false;
  if (suffix == QStringLiteral("png")) {
    ok = savePng(path, width, height);
  } else if (suffix == QStringLiteral("pdf")) {
    ok = savePdf(path, width, height, QCP::epNoCosmetic);
  } else {
    return MakeError(ErrorCode::kInvalidArgument,
                     "plot export: " + path.toStdString() + ": use a .png or .pdf file name");
  }
  if (!ok) {
    return MakeError(ErrorCode::kIo, "plot export: could not write " + path.toStdString());
  }
  return {};
}

void PlotView::layOutAt(QSize size) {
  if (size.isValid()) setViewport(QRect(QPoint(0, 0), size));
  updateLayout();
}

bool PlotView::isEmpty() const {
  auto* self = const_cast<PlotView*>(this);  // QCustomPlot's accessors are not const
  for (int i = 0; i < plottableCount(); ++i) {
    bool found = false;
    self->plottable(i)->getKeyRange(found);
    if (found) return false;
  }
  return true;
}

void PlotView::draw(QCPPainter* painter) {
  if (!showsPlaceholder()) {
    QCustomPlot::draw(painter);
    return;
  }
  const QRect area = viewport();
  painter->fillRect(area, QColor(250, 250, 250));
  painter->setPen(QColor(120, 120, 120));
  painter->setFont(QFont(font().family(), 9));
  painter->drawText(area.adjusted(16, 16, -16, -16), Qt::AlignCenter | Qt::TextWordWrap,
                    placeholder_);
}

void PlotView::padForMarkers(double fraction) {
  bool markers = false;
  for (int g = 0; g < graphCount(); ++g) {
    markers = markers || (graph(g)->visible() && graph(g)->lineStyle() == QCPGraph::lsNone &&
                          !graph(g)->data()->isEmpty());
  }
  if (!markers) return;
  for (QCPAxis* axis : {xAxis, yAxis}) {
    if (axis->scaleType() == QCPAxis::stLinear) axis->scaleRange(1.0 + 2.0 * fraction);
  }
}

void PlotView::resizeEvent(QResizeEvent* event) {
  QCustomPlot::resizeEvent(event);
  if (property(kPlaceLegendProperty).toBool() && !showsPlaceholder()) {
    PlaceLegendClear(this, event->size());
    replot(rpQueuedReplot);
  }
}

void PlotView::resetView() {
  rescaleAxes(true);
  replot();
}

void PlotView::mouseDoubleClickEvent(QMouseEvent* event) {
  resetView();
  QCustomPlot::mouseDoubleClickEvent(event);
}

void PlotView::contextMenuEvent(QContextMenuEvent* event) {
  QMenu menu(this);
  menu.addAction(tr("Reset view"), this, &PlotView::resetView);
  auto save = [this](const QString& filter) {
    const QString path = SaveFileName(this, tr("Export plot"), filter);
    if (!path.isEmpty()) (void)exportTo(path);
  };
  menu.addAction(tr("Export PNG..."), this, [save] { save(QStringLiteral("PNG (*.png)")); });
  menu.addAction(tr("Export PDF..."), this, [save] { save(QStringLiteral("PDF (*.pdf)")); });
  menu.exec(event->globalPos());
}

}  // namespace probecal::ui
