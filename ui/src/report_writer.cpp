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

void ReportWriter::table(const QList<QStringList>& rows, const std::vector<double>& widths) {
  if (rows.isEmpty()) return;
  constexpr int kRow = 17;
  int columns = 0;
  for (const auto& r : rows) columns = std::max(columns, static_cast<int>(r.size()));
  std::vector<int> x(static_cast<std::size_t>(columns) + 1, kMargin);
  for (int c = 0; c < columns; ++c) {
    const double f = widths.size() == static_cast<std::size_t>(columns) ? widths[c] : 1.0 / columns;
    x[c + 1] = x[c] + static_cast<int>(f * kContentWidth);
  }
  for (int r = 0; r < rows.size(); ++r) {
    Reserve(kRow + (r == 0 ? 4 : 0));
    const int y = y_;
    const QStringList row = rows[r];
    const bool header = r == 0;
    pages_.back().push_back([row, y, x, header](QCPPainter& p) {
      const QFont font = Font(8, header);
      const QFontMetrics metrics(font);
      p.setFont(font);
      p.setPen(Qt::black);
      if (header)
        p.fillRect(QRect(x.front(), y, x.back() - x.front(), kRow), QColor(230, 230, 230));
      for (int c = 0; c < row.size() && c + 1 < static_cast<int>(x.size()); ++c) {
        const int width = x[c + 1] - x[c] - 6;
        p.drawText(QRect(x[c] + 3, y, width, kRow),
                   (c == 0 ? Qt::AlignLeft : Qt::AlignRight) | Qt::AlignVCenter,
                   metrics.elidedText(row[c], Qt::ElideMiddle, width));
      }
      p.setPen(QPen(QColor(180, 180, 180), 0.5));
      p.drawLine(QLineF(x.front(), y + kRow, x.back(), y + kRow));
    });
    y_ += kRow;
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
