// A report document of A4 pages: headings, paragraphs, tables and plots, laid out top to bottom
// with page breaks, drawn with the GUI's own plot code (QCustomPlot::toPainter, vector output).
// The same pages go to a PDF (written through QSaveFile: a failed write leaves no file) or,
// one at a time, to a PNG (the picture of a page in the docs). Needs a QApplication; headless
// with QT_QPA_PLATFORM=offscreen.
#pragma once

#include <QList>
#include <QString>
#include <QStringList>

#include <functional>
#include <memory>
#include <vector>

#include "probecal/core/error.hpp"

class QCPPainter;

namespace probecal::ui {

class PlotView;

class ReportWriter {
 public:
  // A4 at 96 units per inch: 794 x 1123, margins of 48.
  static constexpr int kPageWidth = 794;
  static constexpr int kPageHeight = 1123;
  static constexpr int kMargin = 48;

  explicit ReportWriter(QString title);
  ~ReportWriter();

  void heading(const QString& text);
  void paragraph(const QString& text);
  // First row: the header. Each column is as wide as its widest text; the room left over is
  // shared in the proportions `widths` gives (equally without it); where the texts do not fit,
  // the widest columns wrap. Nothing is elided.
  void table(const QList<QStringList>& rows, const std::vector<double>& widths = {});
  // The plots of one row, side by side, `height` tall; the writer keeps them alive.
  void plots(std::vector<std::unique_ptr<PlotView>> row, int height);
  void newPage();

  [[nodiscard]] int pageCount() const { return static_cast<int>(pages_.size()); }
  // The plots as laid out for their pages (each at the size it is drawn at), for the tests.
  [[nodiscard]] const std::vector<std::unique_ptr<PlotView>>& plotViews() const { return plots_; }
  Status writePdf(const QString& path) const;
  Status writePng(const QString& path, int page, double scale = 2.0) const;

 private:
  using Op = std::function<void(QCPPainter&)>;
  void Reserve(int height);  // page break when `height` does not fit
  void Draw(QCPPainter& painter, int page) const;

  QString title_;
  std::vector<std::vector<Op>> pages_;
  std::vector<std::unique_ptr<PlotView>> plots_;
  int y_ = kMargin;
};

}  // namespace probecal::ui
