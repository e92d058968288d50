// Every plot of the workstation: a QCustomPlot that can be zoomed (wheel) and panned (drag),
// reset to its data, and exported as PNG or PDF from its context menu or from code (the reports
// and the screenshots use the same path). A plot with no data draws its placeholder, the text
// that says what will appear there, instead of empty axes (issue 20).
#pragma once

#include <QString>

#include "probecal/core/error.hpp"
#include "probecal/ui/qcustomplot.hpp"

namespace probecal::ui {

// File dialogs that start in the folder last used by any dialog of the workstation (kept in
// QSettings as folders/last) and remember the folder chosen. Empty: cancelled.
QString OpenFileName(QWidget* parent, const QString& caption, const QString& filter);
QStringList OpenFileNames(QWidget* parent, const QString& caption, const QString& filter);
QString SaveFileName(QWidget* parent, const QString& caption, const QString& filter);

class PlotView : public QCustomPlot {
  Q_OBJECT

 public:
  explicit PlotView(QWidget* parent = nullptr);

  // PNG or PDF by the file's suffix; width/height 0: the widget's size (PDF in points).
  Status exportTo(const QString& path, int width = 0, int height = 0);
  // Rescales every axis to its data (the "reset view" of the menu).
  void resetView();
  // Lays the plot out (axes, margins, legend) at `size` as a draw at that size would, without
  // drawing (invalid: the current viewport), so that geometry can be read before the draw.
  void layOutAt(QSize size);
  // Widens each linear axis by `fraction` of its range at both ends when a graph is drawn as
  // markers, so that none is cut by the frame (after rescaleAxes).
  void padForMarkers(double fraction = 0.04);
  // What an empty plot says instead of its axes; shown while no plottable holds data.
  void setPlaceholder(const QString& text) { placeholder_ = text; }
  [[nodiscard]] QString placeholder() const { return placeholder_; }
  // True when no plottable holds a finite point: what draws the placeholder.
  [[nodiscard]] bool isEmpty() const;
  [[nodiscard]] bool showsPlaceholder() const { return !placeholder_.isEmpty() && isEmpty(); }

 protected:
  void draw(QCPPainter* painter) override;
  // A plot whose legend was placed clear of its data places it again at its new size.
  void resizeEvent(QResizeEvent* event) override;
  void contextMenuEvent(QContextMenuEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;

 private:
  QString placeholder_;
};

}  // namespace probecal::ui
