// The validation error map: per-bin RMSE over the (beta, alpha) plane as a colour map.
#include <algorithm>
#include <cmath>
#include <limits>

#include "probecal/ui/fit_panel.hpp"
#include "probecal/ui/plot_view.hpp"

namespace probecal::ui {

void DrawErrorMap(PlotView* plot, const ValidationReport& report, bool alpha,
                  const QString& title) {
  plot->clearPlottables();
  if (plot->plotLayout()->elementCount() > 1) {  // the colour scale of an earlier map
    plot->plotLayout()->remove(plot->plotLayout()->elementAt(1));
    plot->plotLayout()->simplify();
  }
  plot->xAxis->setLabel(QObject::tr("beta (deg)"));
  plot->yAxis->setLabel(QObject::tr("alpha (deg)"));
  if (report.bins.empty()) {
    plot->replot();
    return;
  }
  const double w = report.bin_width_deg > 0.0 ? report.bin_width_deg : 5.0;
  double b0 = std::numeric_limits<double>::infinity(), a0 = b0;
  double b1 = -b0, a1 = -b0;
  for (const auto& bin : report.bins) {
    b0 = std::min(b0, bin.beta_lo_deg), b1 = std::max(b1, bin.beta_hi_deg);
    a0 = std::min(a0, bin.alpha_lo_deg), a1 = std::max(a1, bin.alpha_hi_deg);
  }
  const int nx = std::max(1, static_cast<int>(std::lround((b1 - b0) / w)));
  const int ny = std::max(1, static_cast<int>(std::lround((a1 - a0) / w)));
  auto* map = new QCPColorMap(plot->xAxis, plot->yAxis);
  map->data()->setSize(nx, ny);
  map->data()->setRange(QCPRange(b0 + w / 2, b1 - w / 2), QCPRange(a0 + w / 2, a1 - w / 2));
  map->data()->fill(std::numeric_limits<double>::quiet_NaN());
  for (const auto& bin : report.bins) {
    const int ix = static_cast<int>(std::floor((bin.beta_lo_deg - b0) / w + 0.5));
    const int iy = static_cast<int>(std::floor((bin.alpha_lo_deg - a0) / w + 0.5));
    const double v = alpha ? bin.alpha_deg.rmse : bin.beta_deg.rmse;
    if (ix >= 0 && ix < nx && iy >= 0 && iy < ny && std::isfinite(v)) {
      map->data()->setCell(ix, iy, v);
    }
  }
  QCPColorGradient gradient(QCPColorGradient::gpThermal);
  gradient.setNanHandling(QCPColorGradient::nhTransparent);
  map->setGradient(gradient);
  map->setInterpolate(false);
  auto* scale = new QCPColorScale(plot);
  plot->plotLayout()->addElement(0, 1, scale);
  scale->setLabel(title);
  map->setColorScale(scale);
  map->rescaleDataRange(true);
  plot->rescaleAxes();
  plot->replot();
}

}  // namespace probecal::ui
