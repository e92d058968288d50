#include "probecal/ui/flight_plots.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "probecal/ui/legend_placement.hpp"
#include "probecal/ui/plot_view.hpp"

namespace probecal::ui {
namespace {

const QColor kBefore(150, 150, 150), kAfter(31, 119, 180), kReference(214, 39, 40);
constexpr double kDegree = 3.14159265358979323846 / 180.0;

QCPGraph* Line(PlotView* plot, const QString& name, QColor colour, double width = 1.0) {
  QCPGraph* g = plot->addGraph();
  g->setName(name);
  g->setPen(QPen(colour, width));
  g->setAdaptiveSampling(true);
  return g;
}

QString Num(double v, int digits) {
  return std::isfinite(v) ? QString::number(v, 'f', digits) : QStringLiteral("-");
}

// Time axis: seconds from the first wind sample.
void AddSpeed(QCPGraph* g, const flight::WindSeries& w, double t0) {
  QVector<double> x, y;
  x.reserve(static_cast<qsizetype>(w.size()));
  y.reserve(static_cast<qsizetype>(w.size()));
  for (std::size_t i = 0; i < w.size(); ++i) {
    x.push_back(w.time_unix_s[i] - t0);
    y.push_back(w.speed[i]);  // NaN samples leave gaps
  }
  g->setData(x, y, true);
}

// A graph's keys must ascend: the levels in height order.
std::vector<const profile::LevelWind*> SortedByHeight(const std::vector<profile::LevelWind>& v) {
  std::vector<const profile::LevelWind*> order;
  for (const auto& l : v) order.push_back(&l);
  std::sort(order.begin(), order.end(),
            [](auto* x, auto* y) { return x->altitude_m < y->altitude_m; });
  return order;
}

void Finish(PlotView* plot, const QString& x, const QString& y) {
  plot->xAxis->setLabel(x);
  plot->yAxis->setLabel(y);
  plot->legend->setVisible(true);
  plot->rescaleAxes();
  plot->padForMarkers();  // the ground reference's markers whole
  PlaceLegendClear(plot);
  plot->replot();
}

}  // namespace

void DrawAlignedStreams(PlotView* plot, const calibration::FlightAnalysis& a) {
  plot->clearGraphs();
  const auto& al = a.aligned;
  QVector<double> t, ground, air;
  const auto& w = a.after ? *a.after : a.before;
  for (std::size_t i = 0; i < al.size() && i < w.size(); ++i) {
    t.push_back(al.time_s[i] - al.time_s.front());
    ground.push_back(std::hypot(al.vn[i], al.ve[i]));
    air.push_back(w.airspeed_mps[i]);
  }
  Line(plot, QObject::tr("INS ground speed"), QColor(44, 160, 44))->setData(t, ground, true);
  Line(plot, QObject::tr("probe airspeed"), kAfter)->setData(t, air, true);
  Finish(plot, QObject::tr("time (s)"), QObject::tr("speed (m/s)"));
}

void DrawWindBeforeAfter(PlotView* plot, const calibration::FlightAnalysis& a) {
  plot->clearGraphs();
  if (a.before.size() == 0) return;
  const double t0 = a.before.time_unix_s.front();
  AddSpeed(Line(plot, QObject::tr("before correction"), kBefore), a.before, t0);
  if (a.after) AddSpeed(Line(plot, QObject::tr("after correction"), kAfter, 1.2), *a.after, t0);
  if (a.reference) {
    QCPGraph* g = Line(plot, QObject::tr("ground reference"), kReference);
    g->setLineStyle(QCPGraph::lsNone);
    g->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssDisc, QColor(214, 39, 40, 110), 3));
    QVector<double> x, y;
    for (std::size_t i = 0; i < a.reference->size(); ++i) {
      x.push_back(a.reference->time_unix_s[i] - t0);
      y.push_back(std::hypot(a.reference->u[i], a.reference->v[i]));
    }
    g->setData(x, y, true);
  }
  Finish(plot, QObject::tr("time (s)"), QObject::tr("horizontal wind (m/s)"));
}

void DrawSpeedSpectra(PlotView* plot, const calibration::FlightAnalysis& a) {
  plot->clearGraphs();
  plot->clearItems();
  auto add = [&](const signal::Spectrum& s, const QString& name, QColor c) {
    QVector<double> f(s.frequency_hz.begin(), s.frequency_hz.end());
    QVector<double> d(s.density.begin(), s.density.end());
    Line(plot, name, c, 1.2)->setData(f, d, true);
  };
  add(a.spectrum_before, QObject::tr("before"), kBefore);
  if (a.after) add(a.spectrum_after, QObject::tr("after"), kAfter);
  for (QCPAxis* axis : {plot->xAxis, plot->yAxis}) {
    axis->setScaleType(QCPAxis::stLogarithmic);
    axis->setTicker(QSharedPointer<QCPAxisTickerLog>(new QCPAxisTickerLog));
  }
  if (a.correction && a.correction->orbit_peak) {
    auto* line = new QCPItemStraightLine(plot);
    const double f = a.correction->orbit_peak->orbit_frequency_hz;
    line->point1->setCoords(f, 1e-6);
    line->point2->setCoords(f, 1e6);
    line->setPen(QPen(kReference, 1, Qt::DashLine));
  }
  Finish(plot, QObject::tr("frequency (Hz)"), QObject::tr("speed PSD (m²/s²/Hz)"));
}

void DrawWindProfile(PlotView* plot, const calibration::FlightAnalysis& a, ProfileQuantity what) {
  plot->clearPlottables();
  plot->setPlaceholder(
      QObject::tr("no loiter levels in this flight: a level is a steady height "
                  "held for at least 60 s (as flight profile finds them)"));
  const bool speed = what == ProfileQuantity::kSpeed;
  // Directions unwrapped around the circular mean of the levels (a profile across north).
  double centre = 0.0;
  if (!speed) {
    double s = 0.0, c = 0.0;
    for (const auto& l : a.profile_before) {
      s += std::sin(l.from_direction_deg * kDegree), c += std::cos(l.from_direction_deg * kDegree);
    }
    centre = std::atan2(s, c) / kDegree;
    if (centre < 0.0) centre += 360.0;
  }
  const auto value = [&](double speed_mps, double direction_deg) {
    if (speed) return speed_mps;
    return centre + std::remainder(direction_deg - centre, 360.0);
  };
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& l : a.profile_before)
    lo = std::min(lo, l.altitude_m), hi = std::max(hi, l.altitude_m);
  const double offset = 0.012 * std::max(hi - lo, 20.0);  // before and after side by side
  const auto add = [&](const std::vector<profile::LevelWind>& levels, const QString& name,
                       QColor colour, double shift) {
    if (levels.empty()) return;
    QVector<double> h, v, sd, sem;
    for (const auto* l : SortedByHeight(levels)) {
      h.push_back(l->altitude_m - a.height_datum_m + shift);
      v.push_back(value(l->speed_mps, l->from_direction_deg));
      sd.push_back(speed ? l->speed_sd_mps : l->direction_sd_deg);
      sem.push_back(speed ? l->speed_sem_mps : l->direction_sem_deg);
    }
    auto* g = new QCPGraph(plot->yAxis, plot->xAxis);  // key: height (vertical)
    g->setName(name);
    g->setLineStyle(QCPGraph::lsNone);  // repeated visits of a height: no zig-zag through them
    g->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssDisc, colour, 6));
    g->setData(h, v, true);
    for (const bool spread : {true, false}) {
      auto* bars = new QCPErrorBars(plot->yAxis, plot->xAxis);
      bars->removeFromLegend();
      bars->setDataPlottable(g);
      bars->setErrorType(QCPErrorBars::etValueError);
      bars->setPen(QPen(colour, spread ? 1.0 : 3.0));
      bars->setWhiskerWidth(spread ? 6 : 0);
      bars->setData(spread ? sd : sem);
    }
  };
  add(a.profile_before, QObject::tr("before correction"), kBefore, a.after ? -offset : 0.0);
  if (a.after) add(a.profile_after, QObject::tr("after correction"), kAfter, offset);
  if (a.reference_wind && a.reference_wind->height_m && !a.profile_before.empty()) {
    const auto& r = *a.reference_wind;
    auto* g = new QCPGraph(plot->yAxis, plot->xAxis);
    g->setName(QObject::tr("ground reference"));
    g->setLineStyle(QCPGraph::lsNone);
    g->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssDiamond, kReference, 8));
    g->setData({*r.height_m}, {value(r.speed_mps, r.from_direction_deg)});
    auto* bars = new QCPErrorBars(plot->yAxis, plot->xAxis);
    bars->removeFromLegend();
    bars->setDataPlottable(g);
    bars->setPen(QPen(kReference, 1.0));
    bars->setData({speed ? r.speed_sd_mps : r.direction_sd_deg});
  }
  plot->xAxis->setLabel(speed ? QObject::tr("wind speed (m/s)") : QObject::tr("wind from (deg)"));
  plot->yAxis->setLabel(QString::fromStdString(a.height_label));
  plot->legend->setVisible(!a.profile_before.empty());
  plot->rescaleAxes();
  // Room around the points and bars: nothing on the frame.
  for (QCPAxis* axis : {plot->xAxis, plot->yAxis}) {
    const QCPRange r = axis->range();
    const double pad = std::max(0.08 * r.size(), axis == plot->yAxis ? 5.0 : 0.2);
    axis->setRange(r.lower - pad, r.upper + pad);
  }
  PlaceLegendClear(plot);
  plot->replot();
}

QList<QStringList> BiasTableRows(const calibration::FlightAnalysis& a) {
  QList<QStringList> rows{{QObject::tr("parameter"), QObject::tr("applied"),
                           QObject::tr("uncertainty (1 sigma)"), QObject::tr("decision")}};
  if (!a.correction) return rows;
  const auto& p = a.correction->parameters;
  const auto u = bias::Uncertainty(*a.correction);
  const double values[] = {p.delta_theta_deg, p.delta_phi_deg, p.delta_gamma_deg, p.zeta,
                           p.delta_t_s};
  const char* names[] = {"delta theta (pitch, deg)", "delta phi (roll, deg)",
                         "delta gamma (heading, deg)", "zeta (dynamic pressure factor)",
                         "delta t (probe lag, s)"};
  const int digits[] = {3, 3, 3, 4, 3};
  for (int k = 0; k < 5; ++k) {
    // Issue 24: a bias the segment does not determine stays at its null value, and says why
    // (the reason's first clause; the whole of it is in flight correct --json).
    const bias::ParameterDecision& d = a.correction->decisions[static_cast<std::size_t>(k)];
    QString decision = QObject::tr("applied");
    if (!d.applied) {
      const std::string why = d.reason.substr(0, d.reason.find(" ("));
      decision = QString::fromStdString(why);
    }
    rows.push_back(
        {QObject::tr(names[k]), Num(values[k], digits[k]), Num(u[k], digits[k] + 1), decision});
  }
  return rows;
}

QList<QStringList> OffsetTableRows(const calibration::FlightAnalysis& a) {
  QList<QStringList> rows{{QObject::tr("stream"), QObject::tr("method"), QObject::tr("offset (s)"),
                           QObject::tr("1 sigma (ms)"), QObject::tr("drift (ppm)"),
                           QObject::tr("reference lag (s)"), QObject::tr("signals")}};
  for (const auto& o : a.aligned.offsets) {
    const bool utc = std::abs(o.offset_s) > 1e6;  // to Unix time: printed as such
    QString lag = QStringLiteral("-");
    if (std::isfinite(o.reference_time_constant_s)) {
      lag = Num(o.reference_time_constant_s, 3);
      if (std::isfinite(o.reference_time_constant_uncertainty_s)) {
        lag += QStringLiteral(" ± ") + Num(o.reference_time_constant_uncertainty_s, 3);
      }
    }
    rows.push_back({QString::fromStdString(o.stream), QString::fromStdString(o.method),
                    utc ? QString::number(o.offset_s, 'f', 3) : Num(o.offset_s, 4),
                    Num(1e3 * o.uncertainty_s, 2), Num(o.drift_ppm, 1), lag,
                    QString::fromStdString(o.signals)});
  }
  return rows;
}

QList<QStringList> ReferenceTableRows(const calibration::FlightAnalysis& a) {
  QList<QStringList> rows{{QObject::tr("vs ground reference"), QObject::tr("pairs"),
                           QObject::tr("speed diff (m/s)"), QObject::tr("speed sd"),
                           QObject::tr("speed r"), QObject::tr("direction diff (deg)")}};
  auto add = [&](const char* name, const std::optional<bias::ReferenceComparison>& c) {
    if (!c) return;
    rows.push_back({QObject::tr(name), QString::number(c->speed.pairs),
                    Num(c->speed.mean_difference, 3), Num(c->speed.sd_difference, 3),
                    Num(c->speed.correlation, 3), Num(c->direction.mean_difference, 2)});
  };
  add("before correction", a.reference_before);
  add("after correction", a.reference_after);
  return rows;
}

}  // namespace probecal::ui
