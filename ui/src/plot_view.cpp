#include "probecal/ui/plot_view.hpp"

#include <QContextMenuEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QMenu>

namespace probecal::ui {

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
    const QString path = QFileDialog::getSaveFileName(this, tr("Export plot"), QString(), filter);
    if (!path.isEmpty()) (void)exportTo(path);
  };
  menu.addAction(tr("Export PNG..."), this, [save] { save(QStringLiteral("PNG (*.png)")); });
  menu.addAction(tr("Export PDF..."), this, [save] { save(QStringLiteral("PDF (*.pdf)")); });
  menu.exec(event->globalPos());
}

}  // namespace probecal::ui
