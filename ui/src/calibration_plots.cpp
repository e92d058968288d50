#include "probecal/ui/calibration_plots.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "probecal/core/coefficients.hpp"
#include "probecal/core/flow_angles.hpp"
#include "probecal/core/units.hpp"
#include "probecal/ui/legend_placement.hpp"
#include "probecal/ui/plot_view.hpp"

namespace probecal::ui {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Removes what an earlier drawing left: plottables and the colour scale beside the axes.
void Reset(PlotView* plot) {
  plot->clearPlottables();
  plot->clearGraphs();
  if (plot->plotLayout()->elementCount() > 1) {
    plot->plotLayout()->remove(plot->plotLayout()->elementAt(1));
    plot->plotLayout()->simplify();
  }
}

// Viridis (van der Walt & Smith, matplotlib's default; CC0), perceptually uniform and readable in
// grey and by colour-blind readers, at nine stops: every colour map of the plots and reports uses
// it (issue 20: a rainbow "jet" put false edges into smooth surfaces).
QCPColorGradient Viridis() {
  QCPColorGradient g;
  g.setColorInterpolation(QCPColorGradient::ciRGB);
  const char* stops[] = {"#440154", "#472c7a", "#3b528b", "#2c728e", "#21918c",
                         "#28ae80", "#5ec962", "#addc30", "#fde725"};
  for (int k = 0; k < 9; ++k) g.setColorStopAt(k / 8.0, QColor(QLatin1String(stops[k])));
  g.setNanHandling(QCPColorGradient::nhTransparent);
  return g;
}

QCPColorMap* NewColorMap(PlotView* plot, const QString& title) {
  auto* map = new QCPColorMap(plot->xAxis, plot->yAxis);
  const QCPColorGradient gradient = Viridis();
  map->setGradient(gradient);
  map->setInterpolate(false);
  auto* scale = new QCPColorScale(plot);
  plot->plotLayout()->addElement(0, 1, scale);
  scale->setLabel(title + QObject::tr(" (viridis)"));
  map->setColorScale(scale);
  scale->setGradient(gradient);  // the scale's gradient is the one drawn
  return map;
}

// The colour range from the finite cells only (QCustomPlot's own bounds do not skip NaN cells).
void SetFiniteDataRange(QCPColorMap* map, bool symmetric) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  const int nx = map->data()->keySize(), ny = map->data()->valueSize();
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      const double v = map->data()->cell(i, j);
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    }
  }
  if (!(lo <= hi)) lo = 0.0, hi = 1.0;
  if (symmetric) hi = std::max(std::abs(lo), std::abs(hi)), lo = -hi;
  if (hi - lo < 1e-12) lo -= 0.5e-12, hi += 0.5e-12;
  map->setDataRange(QCPRange(lo, hi));
}

QCPGraph* Scatter(PlotView* plot, const QString& name, QCPScatterStyle::ScatterShape shape,
                  QColor colour, double size) {
  QCPGraph* g = plot->addGraph();
  g->setName(name);
  g->setLineStyle(QCPGraph::lsNone);
  g->setScatterStyle(QCPScatterStyle(shape, colour, size));
  return g;
}

}  // namespace

void DrawMeasuredGrid(PlotView* plot, const std::vector<calibration::SweepPoint>& points) {
  Reset(plot);
  using calibration::PointKind;
  QCPGraph* grid =
      Scatter(plot, QObject::tr("grid (fitted)"), QCPScatterStyle::ssDisc, QColor(31, 119, 180), 4);
  QCPGraph* validation = Scatter(plot, QObject::tr("validation (held out)"),
                                 QCPScatterStyle::ssCross, QColor(214, 39, 40), 6);
  QCPGraph* reference = Scatter(plot, QObject::tr("drift re-visits"), QCPScatterStyle::ssCircle,
                                QColor(120, 120, 120), 8);
  for (const auto& p : points) {
    QCPGraph* g = p.kind == PointKind::kValidation  ? validation
                  : p.kind == PointKind::kReference ? reference
                                                    : grid;
    g->addData(p.beta_deg, p.alpha_deg);
  }
  // A kind with no points has no legend entry (issue 20: an empty "drift re-visits").
  for (QCPGraph* g : {grid, validation, reference}) {
    if (g->dataCount() == 0) g->removeFromLegend();
  }
  plot->xAxis->setLabel(QObject::tr("beta (deg)"));
  plot->yAxis->setLabel(QObject::tr("alpha (deg)"));
  plot->legend->setVisible(true);
  plot->rescaleAxes();
  plot->xAxis->scaleRange(1.1);
  plot->yAxis->scaleRange(1.1);
  PlaceLegendClear(plot);
  plot->replot();
}

void DrawSpider(PlotView* plot, const std::vector<calibration::SweepPoint>& points,
                CoefficientDefinition definition, const PortMap& ports) {
  Reset(plot);
  QCPGraph* g =
      Scatter(plot, QObject::tr("points"), QCPScatterStyle::ssDisc, QColor(31, 119, 180), 4);
  for (const auto& p : points) {
    auto hole = [&](int n) { return p.channels[static_cast<std::size_t>(n - 1)].mean; };
    const ProbeCoefficients c = ComputeCoefficients(
        definition, HolePressures{hole(ports.centre), hole(ports.right), hole(ports.left),
                                  hole(ports.down), hole(ports.up)});
    if (std::isfinite(c.cp_yaw) && std::isfinite(c.cp_pitch)) g->addData(c.cp_yaw, c.cp_pitch);
  }
  plot->xAxis->setLabel(QObject::tr("Cp_yaw"));
  plot->yAxis->setLabel(QObject::tr("Cp_pitch"));
  plot->rescaleAxes();
  plot->xAxis->scaleRange(1.08);  // no point on the frame
  plot->yAxis->scaleRange(1.08);
  plot->replot();
}

namespace {

// A local surface over its points' range, masked as the polynomial ones are (inside the
// calibrated cone, and so is the straight line to the cell from the centre of the range), the
// line judged on the grid itself: a local surface costs a small solve per evaluation.
bool DrawLocalSurface(PlotView* plot, const SpeedCalibration& speed, SurfaceOutput output,
                      const QString& title) {
  if (!speed.local) return false;
  const InputScaling& s = speed.local->scaling();
  constexpr int kCells = 121;
  auto* map = NewColorMap(plot, title);
  map->data()->setSize(kCells, kCells);
  map->data()->setRange(QCPRange(s.centre[0] - s.half_range[0], s.centre[0] + s.half_range[0]),
                        QCPRange(s.centre[1] - s.half_range[1], s.centre[1] + s.half_range[1]));
  double v[kSurfaceOutputCount];
  std::vector<char> within(kCells * kCells);
  std::vector<double> value(kCells * kCells);
  for (int i = 0; i < kCells; ++i) {
    for (int j = 0; j < kCells; ++j) {
      double cx = 0.0, cy = 0.0;
      map->data()->cellToCoord(i, j, &cx, &cy);
      speed.local->Evaluate(cx, cy, v);
      const FlowAngles f{units::DegToRad(v[0]), units::DegToRad(v[1])};
      const double cone = units::RadToDeg(ConeRollFromFlowAngles(f).cone_rad);
      within[i * kCells + j] = std::isfinite(cone) && cone <= speed.max_cone_deg + 1.0;
      value[i * kCells + j] = v[static_cast<int>(output)];
    }
  }
  int ci = 0, cj = 0;
  map->data()->coordToCell(s.centre[0], s.centre[1], &ci, &cj);
  constexpr int kRaySteps = 24;
  for (int i = 0; i < kCells; ++i) {
    for (int j = 0; j < kCells; ++j) {
      bool inside = within[i * kCells + j] != 0;
      for (int k = 1; k < kRaySteps && inside; ++k) {
        const double f = static_cast<double>(k) / kRaySteps;
        const int ri = static_cast<int>(std::lround(ci + f * (i - ci)));
        const int rj = static_cast<int>(std::lround(cj + f * (j - cj)));
        inside = within[std::clamp(ri, 0, kCells - 1) * kCells + std::clamp(rj, 0, kCells - 1)];
      }
      map->data()->setCell(i, j, inside ? value[i * kCells + j] : kNaN);
    }
  }
  SetFiniteDataRange(map, false);
  plot->xAxis->setLabel(QObject::tr("Cp_yaw"));
  plot->yAxis->setLabel(QObject::tr("Cp_pitch"));
  plot->rescaleAxes();
  plot->replot();
  return true;
}

}  // namespace

bool DrawCoefficientSurface(PlotView* plot, const SpeedCalibration& speed, SurfaceOutput output,
                            const QString& title) {
  Reset(plot);
  if (speed.methods[static_cast<int>(output)] == SurfaceMethod::kLocal) {
    return DrawLocalSurface(plot, speed, output, title);
  }
  if (!speed.UsesPolynomials()) return false;
  const auto& alpha = speed.surfaces[static_cast<int>(SurfaceOutput::kAlpha)];
  const auto& beta = speed.surfaces[static_cast<int>(SurfaceOutput::kBeta)];
  const auto& surface = speed.surfaces[static_cast<int>(output)];
  const InputScaling& s = surface.scaling;
  constexpr int kCells = 121;
  auto* map = NewColorMap(plot, title);
  const double x0 = s.centre[0] - s.half_range[0], x1 = s.centre[0] + s.half_range[0];
  const double y0 = s.centre[1] - s.half_range[1], y1 = s.centre[1] + s.half_range[1];
  map->data()->setSize(kCells, kCells);
  map->data()->setRange(QCPRange(x0, x1), QCPRange(y0, y1));
  // A cell is calibrated where the surfaces put it inside the calibrated cone, and so is every
  // point on the straight line to it from the centre of the fitted range: the calibrated region
  // is star-shaped about zero flow angle, and a polynomial folding back into the cone in a
  // corner of the range is extrapolation (issue 20: specks in the corners).
  const auto within_cone = [&](double cx, double cy) {
    const FlowAngles f{units::DegToRad(alpha.Evaluate(cx, cy)),
                       units::DegToRad(beta.Evaluate(cx, cy))};
    const double cone = units::RadToDeg(ConeRollFromFlowAngles(f).cone_rad);
    return std::isfinite(cone) && cone <= speed.max_cone_deg + 1.0;
  };
  constexpr int kRaySteps = 24;
  for (int i = 0; i < kCells; ++i) {
    for (int j = 0; j < kCells; ++j) {
      double cx = 0.0, cy = 0.0;
      map->data()->cellToCoord(i, j, &cx, &cy);
      bool inside = within_cone(cx, cy);
      for (int k = 1; k < kRaySteps && inside; ++k) {
        const double f = static_cast<double>(k) / kRaySteps;
        inside =
            within_cone(s.centre[0] + f * (cx - s.centre[0]), s.centre[1] + f * (cy - s.centre[1]));
      }
      map->data()->setCell(i, j, inside ? surface.Evaluate(cx, cy) : kNaN);
    }
  }
  SetFiniteDataRange(map, false);
  plot->xAxis->setLabel(QObject::tr("Cp_yaw"));
  plot->yAxis->setLabel(QObject::tr("Cp_pitch"));
  plot->rescaleAxes();
  plot->replot();
  return true;
}

void DrawErrorMap(PlotView* plot, const ValidationReport& report, bool alpha,
                  const QString& title) {
  Reset(plot);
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
  auto* map = NewColorMap(plot, title);
  map->data()->setSize(nx, ny);
  map->data()->setRange(QCPRange(b0 + w / 2, b1 - w / 2), QCPRange(a0 + w / 2, a1 - w / 2));
  map->data()->fill(kNaN);
  for (const auto& bin : report.bins) {
    const int ix = static_cast<int>(std::floor((bin.beta_lo_deg - b0) / w + 0.5));
    const int iy = static_cast<int>(std::floor((bin.alpha_lo_deg - a0) / w + 0.5));
    const double v = alpha ? bin.alpha_deg.rmse : bin.beta_deg.rmse;
    if (ix >= 0 && ix < nx && iy >= 0 && iy < ny && std::isfinite(v)) {
      map->data()->setCell(ix, iy, v);
    }
  }
  SetFiniteDataRange(map, false);
  // Whole bins: the axes span the outer bins' edges, not their centres (issue 20).
  plot->xAxis->setRange(b0, b1);
  plot->yAxis->setRange(a0, a1);
  plot->replot();
}

void DrawVersionDifference(PlotView* plot, const calibration::CompareReport& r,
                           const QString& title) {
  Reset(plot);
  auto* map = NewColorMap(plot, title);
  map->data()->setSize(r.grid, r.grid);
  map->data()->setRange(QCPRange(r.cp_yaw_range[0], r.cp_yaw_range[1]),
                        QCPRange(r.cp_pitch_range[0], r.cp_pitch_range[1]));
  map->data()->fill(kNaN);
  for (const auto& pt : r.points) {
    int i = 0, j = 0;
    map->data()->coordToCell(pt.cp_yaw, pt.cp_pitch, &i, &j);
    map->data()->setCell(i, j, pt.d_alpha_deg);
  }
  SetFiniteDataRange(map, true);
  plot->xAxis->setLabel(QObject::tr("Cp_yaw"));
  plot->yAxis->setLabel(QObject::tr("Cp_pitch"));
  plot->rescaleAxes();
  plot->replot();
}

}  // namespace probecal::ui
