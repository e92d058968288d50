#include "probecal/ui/report_writer.hpp"

#include <QFontMetrics>
#include <QImage>
#include <QPageSize>
#include <QPdfWriter>
#include <QSaveFile>

#include <algorithm>

#include "probecal/ui/legend_placement.hpp"
#include "probecal/ui/plot_view.hpp"

namespace probecal::ui {
namespace {

constexpr int kContentWidth = ReportWriter::kPageWidth - 2 * ReportWriter::kMargin;

QFont Font(double points, bool bold = false) {
  QFont f(QStringLiteral("DejaVu Sans"));
  f.setPointSizeF(points);
  f.setBold(bold);
  return f;
}

}  // namespace

ReportWriter::ReportWriter(QString title) : title_(std::move(title)) { pages_.emplace_back(); }

ReportWriter::~ReportWriter() = default;

void ReportWriter::Reserve(int height) {
  if (y_ + height > kPageHeight - kMargin && y_ > kMargin) newPage();
}

void ReportWriter::newPage() {
  pages_.emplace_back();
  y_ = kMargin;
}

void ReportWriter::heading(const QString& text) {
  Reserve(40 + 120);  // a heading keeps some of what follows on its page
  const int y = y_;
  pages_.back().push_back([text, y](QCPPainter& p) {
    p.setFont(Font(12, true));
    p.setPen(Qt::black);
    p.drawText(QRect(kMargin, y, kContentWidth, 24), Qt::AlignLeft | Qt::AlignVCenter, text);
    p.drawLine(QLineF(kMargin, y + 25, kMargin + kContentWidth, y + 25));
  });
  y_ += 34;
}

void ReportWriter::paragraph(const QString& text) {
  const QFontMetrics m(Font(8.5));
  const QRect box = m.boundingRect(QRect(0, 0, kContentWidth, 10000), Qt::TextWordWrap, text);
  Reserve(box.height() + 8);
  const int y = y_;
  const int h = box.height() + 4;
  pages_.back().push_back([text, y, h](QCPPainter& p) {
    p.setFont(Font(8.5));
    p.setPen(Qt::black);
    p.drawText(QRect(kMargin, y, kContentWidth, h), Qt::TextWordWrap, text);
  });
  y_ += h + 6;
}

namespace {

// Column widths from the contents (issue 20: headers and cells were elided): each column gets
// its natural width (widest header or cell, padded); room left over goes to the columns in the
// proportions `weights` gives; where the natural widths do not fit, the widest columns are
// capped at a common width (water-filling) and their text wraps.
std::vector<int> ColumnWidths(const QList<QStringList>& rows, int columns,
                              const std::vector<double>& weights) {
  constexpr int kPad = 8;
  const QFontMetrics body(Font(8)), bold(Font(8, true));
  std::vector<int> natural(static_cast<std::size_t>(columns), 2 * kPad);
  for (int r = 0; r < rows.size(); ++r) {
    const QFontMetrics& m = r == 0 ? bold : body;
    for (int c = 0; c < rows[r].size() && c < columns; ++c) {
      auto& w = natural[static_cast<std::size_t>(c)];
      w = std::max(w, m.horizontalAdvance(rows[r][c]) + kPad);
    }
  }
  std::vector<int> width = natural;
  int total = 0;
  for (int w : natural) total += w;
  if (total <= kContentWidth) {
    const bool weighted = weights.size() == static_cast<std::size_t>(columns);
    double sum = 0.0;
    for (int c = 0; c < columns; ++c) sum += weighted ? weights[c] : 1.0;
    int given = 0;
    for (int c = 0; c < columns; ++c) {
      const double f = (weighted ? weights[c] : 1.0) / sum;
      width[c] += static_cast<int>(f * (kContentWidth - total));
      given += width[c];
    }
    width.back() += kContentWidth - given;
    return width;
  }
  // The cap that makes sum(min(natural, cap)) the content width.
  std::vector<int> sorted = natural;
  std::sort(sorted.begin(), sorted.end());
  int below = 0, cap = kContentWidth;
  for (std::size_t k = 0; k < sorted.size(); ++k) {
    const int rest = static_cast<int>(sorted.size() - k);
    const int c = (kContentWidth - below) / rest;
    if (c <= sorted[k]) {
      cap = c;
      break;
    }
    below += sorted[k];
  }
  for (int& w : width) w = std::min(w, std::max(cap, 3 * kPad));
  return width;
}

}  // namespace

void ReportWriter::table(const QList<QStringList>& rows, const std::vector<double>& widths) {
  if (rows.isEmpty()) return;
  constexpr int kRow = 17;
  int columns = 0;
  for (const auto& r : rows) columns = std::max(columns, static_cast<int>(r.size()));
  if (columns == 0) return;
  const std::vector<int> w = ColumnWidths(rows, columns, widths);
  std::vector<int> x(static_cast<std::size_t>(columns) + 1, kMargin);
  for (int c = 0; c < columns; ++c) x[c + 1] = x[c] + w[static_cast<std::size_t>(c)];
  // A column of numbers ("-" for none, "x ± s" allowed) is right-aligned, header included; the
  // first column and columns of text read from the left.
  std::vector<bool> numbers(static_cast<std::size_t>(columns), true);
  numbers[0] = false;
  for (int r = 1; r < rows.size(); ++r) {
    for (int c = 1; c < rows[r].size() && c < columns; ++c) {
      const QString first = rows[r][c].section(QLatin1Char(' '), 0, 0);
      bool ok = first == QStringLiteral("-");
      if (!ok) first.toDouble(&ok);
      if (!ok) numbers[static_cast<std::size_t>(c)] = false;
    }
  }
  for (int r = 0; r < rows.size(); ++r) {
    const QStringList row = rows[r];
    const bool header = r == 0;
    // A row as tall as its tallest wrapped cell.
    const QFontMetrics metrics(Font(8, header));
    int height = kRow;
    for (int c = 0; c < row.size() && c < columns; ++c) {
      const QRect box =
          metrics.boundingRect(QRect(0, 0, x[c + 1] - x[c] - 6, 10000), Qt::TextWordWrap, row[c]);
      height = std::max(height, box.height() + 4);
    }
    Reserve(height + (header ? 4 : 0));
    const int y = y_;
    pages_.back().push_back([row, y, x, header, height, numbers](QCPPainter& p) {
      p.setFont(Font(8, header));
      p.setPen(Qt::black);
      if (header) {
        p.fillRect(QRect(x.front(), y, x.back() - x.front(), height), QColor(230, 230, 230));
      }
      for (int c = 0; c < row.size() && c + 1 < static_cast<int>(x.size()); ++c) {
        const int width = x[c + 1] - x[c] - 6;
        const bool left = !numbers[static_cast<std::size_t>(c)];
        p.drawText(QRect(x[c] + 3, y, width, height),
                   (left ? Qt::AlignLeft : Qt::AlignRight) | Qt::AlignVCenter | Qt::TextWordWrap,
                   row[c]);
      }
      p.setPen(QPen(QColor(180, 180, 180), 0.5));
      p.drawLine(QLineF(x.front(), y + height, x.back(), y + height));
    });
    y_ += height;
  }
  y_ += 10;
}

void ReportWriter::plots(std::vector<std::unique_ptr<PlotView>> row, int height) {
  if (row.empty()) return;
  Reserve(height + 8);
  const int y = y_;
  const int n = static_cast<int>(row.size());
  const int gap = 12;
  const int w = (kContentWidth - (n - 1) * gap) / n;
  for (int i = 0; i < n; ++i) {
    PlotView* plot = row[static_cast<std::size_t>(i)].get();
    plot->resize(w, height);
    PlaceLegendClear(plot, QSize(w, height));  // at the size it is drawn at
    const int x = kMargin + i * (w + gap);
    pages_.back().push_back([plot, x, y, w, height](QCPPainter& p) {
      p.save();
      p.translate(x, y);
      plot->toPainter(&p, w, height);
      p.restore();
    });
    plots_.push_back(std::move(row[static_cast<std::size_t>(i)]));
  }
  y_ += height + 12;
}

void ReportWriter::Draw(QCPPainter& p, int page) const {
  for (const Op& op : pages_[static_cast<std::size_t>(page)]) op(p);
  p.setFont(Font(7));
  p.setPen(QColor(90, 90, 90));
  p.drawText(QRect(kMargin, kPageHeight - kMargin + 12, kContentWidth, 16), Qt::AlignLeft, title_);
  p.drawText(QRect(kMargin, kPageHeight - kMargin + 12, kContentWidth, 16), Qt::AlignRight,
             QStringLiteral("page %1 of %2").arg(page + 1).arg(pageCount()));
}

Status ReportWriter::writePdf(const QString& path) const {
  QSaveFile file(path);
  if (!file.open(QIODevice::WriteOnly)) {
    return MakeError(ErrorCode::kIo, path.toStdString() + ": " + file.errorString().toStdString());
  }
  {
    QPdfWriter pdf(&file);
    pdf.setPageSize(QPageSize(QPageSize::A4));
    pdf.setPageMargins(QMarginsF(0, 0, 0, 0));
    pdf.setResolution(96);
    pdf.setTitle(title_);
    pdf.setCreator(QStringLiteral("probecal"));
    QCPPainter painter;
    if (!painter.begin(&pdf)) {
      file.cancelWriting();
      return MakeError(ErrorCode::kIo, path.toStdString() + ": cannot start the PDF");
    }
    painter.setMode(QCPPainter::pmVectorized);
    painter.setMode(QCPPainter::pmNoCaching);
    painter.setWindow(0, 0, kPageWidth, kPageHeight);
    for (int page = 0; page < pageCount(); ++page) {
      if (page > 0) pdf.newPage();
      Draw(painter, page);
    }
    painter.end();
  }
  if (!file.commit()) {
    return MakeError(ErrorCode::kIo, path.toStdString() + ": " + file.errorString().toStdString());
  }
  return {};
}

Status ReportWriter::writePng(const QString& path, int page, double scale) const {
  if (page < 0 || page >= pageCount()) {
    return MakeError(ErrorCode::kInvalidArgument, "report has no page " + std::to_string(page + 1));
  }
  QImage image(static_cast<int>(kPageWidth * scale), static_cast<int>(kPageHeight * scale),
               QImage::Format_ARGB32_Premultiplied);
  image.fill(Qt::white);
  {
    QCPPainter painter(&image);
    painter.setRenderHint(QPainter::Antialiasing);
    painter.scale(scale, scale);
    Draw(painter, page);
  }
  QSaveFile file(path);
  if (!file.open(QIODevice::WriteOnly) || !image.save(&file, "PNG") || !file.commit()) {
    return MakeError(ErrorCode::kIo, path.toStdString() + ": could not write the PNG");
  }
  return {};
}

}  // namespace probecal::ui
