// SweepPanel: the live traces, the Cp_pitch-Cp_yaw spider and the grid map of progress.
#include "probecal/core/coefficients.hpp"
#include "probecal/core/probe.hpp"
#include "probecal/ui/legend_placement.hpp"
#include "probecal/ui/live_trace_plot.hpp"
#include "probecal/ui/sweep_panel.hpp"

namespace probecal::ui {

void SweepPanel::SetupPlots() {
  pressures_ = new LiveTracePlot({QStringLiteral("P1"), QStringLiteral("P2"), QStringLiteral("P3"),
                                  QStringLiteral("P4"), QStringLiteral("P5"), QStringLiteral("q")},
                                 this);
  pressures_->setWindowSeconds(30.0);
  pressures_->setPlaceholder(tr("the hole pressures and q appear here while a sweep runs"));

  spider_ = new PlotView(this);
  spider_->setPlaceholder(
      tr("the spider of the measured points (Cp_yaw, Cp_pitch) appears here "
         "as the sweep measures them"));
  QCPGraph* cp = spider_->addGraph();
  cp->setLineStyle(QCPGraph::lsNone);
  cp->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssDisc, QColor(31, 119, 180), 5));
  spider_->xAxis->setLabel(tr("Cp_yaw"));
  spider_->yAxis->setLabel(tr("Cp_pitch"));
  spider_->xAxis->setRange(-3, 3);
  spider_->yAxis->setRange(-3, 3);

  grid_ = new PlotView(this);
  grid_->setPlaceholder(
      tr("the sweep's planned and measured pitch/yaw grid appears here once a "
         "plan is chosen"));
  QCPGraph* planned = grid_->addGraph();
  planned->setName(tr("planned"));
  planned->setLineStyle(QCPGraph::lsNone);
  planned->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssCircle, QColor(160, 160, 160), 5));
  QCPGraph* done = grid_->addGraph();
  done->setName(tr("measured"));
  done->setLineStyle(QCPGraph::lsNone);
  done->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssDisc, QColor(44, 160, 44), 6));
  grid_->xAxis->setLabel(tr("yaw (stage deg)"));
  grid_->yAxis->setLabel(tr("pitch (stage deg)"));
  grid_->legend->setVisible(true);
}

void SweepPanel::ShowPlannedGrid(const std::vector<calibration::PlannedPoint>& points) {
  QVector<double> x, y;
  x.reserve(static_cast<qsizetype>(points.size()));
  y.reserve(static_cast<qsizetype>(points.size()));
  for (const auto& p : points) {
    x.push_back(p.yaw_deg);
    y.push_back(p.pitch_deg);
  }
  grid_->graph(0)->setData(x, y);
  grid_->graph(1)->data()->clear();
  grid_->rescaleAxes();
  grid_->xAxis->scaleRange(1.1);
  grid_->yAxis->scaleRange(1.1);
  PlaceLegendClear(grid_);  // the measured points land on the planned ones
  grid_->replot();
}

void SweepPanel::AddMeasuredPoint(const calibration::SweepPoint& p) {
  grid_->graph(1)->addData(p.yaw_deg, p.pitch_deg);
  grid_->replot(QCustomPlot::rpQueuedReplot);
  const PortMap ports = PortMap::AeroprobeStandard();
  auto hole = [&](int n) { return p.channels[static_cast<std::size_t>(n - 1)].mean; };
  const HolePressures h{hole(ports.centre), hole(ports.right), hole(ports.left), hole(ports.down),
                        hole(ports.up)};
  const ProbeCoefficients c = ComputeCoefficients(CoefficientDefinition::kTreasterYocum, h);
  if (std::isfinite(c.cp_yaw) && std::isfinite(c.cp_pitch)) {
    spider_->graph(0)->addData(c.cp_yaw, c.cp_pitch);
    spider_->rescaleAxes();
    spider_->padForMarkers();
    spider_->replot(QCustomPlot::rpQueuedReplot);
  }
}

}  // namespace probecal::ui
