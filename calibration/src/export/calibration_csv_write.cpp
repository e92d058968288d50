// Writing the calibration CSV (layout in calibration_csv_layout.hpp, docs/export-formats.md).
#include <string>
#include <vector>

#include "../calibration_file_format.hpp"
#include "calibration_csv_layout.hpp"
#include "csv_table.hpp"
#include "export_common.hpp"
#include "probecal/calibration/calibration_csv.hpp"
#include "probecal/core/file_io.hpp"

namespace probecal::calibration {
namespace {

using export_format::FormatDouble;
namespace L = csv_layout;

std::string Num(double v) { return FormatDouble(v); }
std::string Int(std::int64_t v) { return std::to_string(v); }
std::string Optional(const std::optional<double>& v) { return v ? FormatDouble(*v) : ""; }
std::string Out(int k) { return std::string(OutputName(k)); }

void WriteMetadata(csv::Writer& w, const CalibrationDocument& d) {
  const ProbeCalibration& c = d.calibration;
  const ProbeDescription& p = c.probe;
  const std::string values[] = {p.serial,
                                p.model,
                                Int(p.hole_count),
                                p.port_numbering,
                                Int(p.ports.centre),
                                Int(p.ports.right),
                                Int(p.ports.left),
                                Int(p.ports.down),
                                Int(p.ports.up),
                                p.ports.body_static ? Int(*p.ports.body_static) : "",
                                std::string(ToString(p.tip.shape)),
                                Optional(p.tip.diameter_m),
                                Optional(p.tip.cone_half_angle_deg),
                                Optional(p.tip.hole_angle_deg),
                                p.notes,
                                std::string(ToString(c.coefficients)),
                                std::string(file_format::kAngleConvention),
                                Num(c.min_denominator_fraction),
                                Num(c.cone_margin_deg),
                                std::string(ToString(c.speed_variable)),
                                Int(static_cast<std::int64_t>(c.speeds.size())),
                                Int(static_cast<std::int64_t>(d.speed_reports.size())),
                                d.validation ? "yes" : "no",
                                d.provenance.software,
                                d.provenance.created_utc,
                                d.provenance.command};
  static_assert(std::size(values) == L::kMetadataKeys.size());
  w.Section("metadata", L::kMetadata);
  for (std::size_t k = 0; k < L::kMetadataKeys.size(); ++k) {
    w.Row({std::string(L::kMetadataKeys[k]), values[k]});
  }
}

void WriteSpeeds(csv::Writer& w, const ProbeCalibration& c) {
  w.Section("speeds", L::kSpeeds);
  for (std::size_t s = 0; s < c.speeds.size(); ++s) {
    const SpeedCalibration& sp = c.speeds[s];
    const FlowConditions& f = sp.conditions;
    w.Row({Int(static_cast<std::int64_t>(s + 1)), MethodsToText(sp.methods), Num(sp.max_cone_deg),
           Int(sp.n_fit), Num(f.mach), Num(f.mach_nominal), Num(f.dynamic_pressure_pa),
           Num(f.static_pressure_pa), Num(f.temperature_k), Num(f.relative_humidity_pct),
           Num(f.density_kg_m3), Num(f.speed_m_s), Num(f.reynolds)});
  }
}

void WritePolynomial(csv::Writer& w, const ProbeCalibration& c) {
  w.Section("poly_surfaces", L::kPolySurfaces);
  for (std::size_t s = 0; s < c.speeds.size(); ++s) {
    if (!c.speeds[s].UsesPolynomials()) continue;
    for (int k = 0; k < kSurfaceOutputCount; ++k) {
      const PolynomialSurface& p = c.speeds[s].surfaces[k];
      w.Row({Int(static_cast<std::int64_t>(s + 1)), Out(k), std::string(file_format::kBasis),
             Int(p.order), Int(TermCount(p.order)), Num(p.scaling.centre[0]),
             Num(p.scaling.centre[1]), Num(p.scaling.half_range[0]), Num(p.scaling.half_range[1])});
    }
  }
  w.Section("poly_coefficients", L::kPolyCoefficients);
  for (std::size_t s = 0; s < c.speeds.size(); ++s) {
    if (!c.speeds[s].UsesPolynomials()) continue;
    for (int k = 0; k < kSurfaceOutputCount; ++k) {
      const PolynomialSurface& p = c.speeds[s].surfaces[k];
      const auto terms = export_format::TermExponents(p.order);
      for (std::size_t t = 0; t < terms.size() && t < p.coefficients.size(); ++t) {
        w.Row({Int(static_cast<std::int64_t>(s + 1)), Out(k), Int(static_cast<std::int64_t>(t)),
               Int(terms[t].first), Int(terms[t].second), Num(p.coefficients[t])});
      }
    }
  }
  w.Section("cross_validation", L::kCrossValidation);
  for (std::size_t s = 0; s < c.speeds.size(); ++s) {
    const SpeedCalibration& sp = c.speeds[s];
    if (!sp.UsesPolynomials() || sp.cv_rmse.cols() != kSurfaceOutputCount) {
      continue;
    }
    for (Eigen::Index r = 0; r < sp.cv_rmse.rows(); ++r) {
      w.Row({Int(static_cast<std::int64_t>(s + 1)), Int(sp.cv_min_order + r), Num(sp.cv_rmse(r, 0)),
             Num(sp.cv_rmse(r, 1)), Num(sp.cv_rmse(r, 2)), Num(sp.cv_rmse(r, 3))});
    }
  }
}

void WriteLocal(csv::Writer& w, const ProbeCalibration& c) {
  auto local_speeds = [&](auto&& row) {
    for (std::size_t s = 0; s < c.speeds.size(); ++s) {
      if (c.speeds[s].UsesLocal() && c.speeds[s].local) {
        row(Int(static_cast<std::int64_t>(s + 1)), *c.speeds[s].local);
      }
    }
  };
  w.Section("local", L::kLocal);
  local_speeds([&](const std::string& s, const LocalSurface& l) {
    w.Row({s, Int(static_cast<std::int64_t>(l.x().size())), Num(l.scaling().centre[0]),
           Num(l.scaling().centre[1]), Num(l.scaling().half_range[0]),
           Num(l.scaling().half_range[1])});
  });
  w.Section("local_settings", L::kLocalSettings);
  local_speeds([&](const std::string& s, const LocalSurface& l) {
    for (int k = 0; k < kSurfaceOutputCount; ++k) {
      w.Row({s, Out(k), Int(l.settings()[k].neighbours), Int(l.settings()[k].degree),
             l.loo_rmse().empty() ? "" : Num(l.loo_rmse()[k])});
    }
  });
  w.Section("local_points", L::kLocalPoints);
  local_speeds([&](const std::string& s, const LocalSurface& l) {
    const Eigen::MatrixXd& v = l.values();
    for (std::size_t i = 0; i < l.x().size(); ++i) {
      const auto r = static_cast<Eigen::Index>(i);
      w.Row({s, Int(static_cast<std::int64_t>(i + 1)), Num(l.x()[i]), Num(l.y()[i]), Num(v(r, 0)),
             Num(v(r, 1)), Num(v(r, 2)), Num(v(r, 3))});
    }
  });
}

std::vector<std::string> Stats(const ErrorStats& s) {
  return {Int(static_cast<std::int64_t>(s.n)),
          Int(static_cast<std::int64_t>(s.invalid)),
          Num(s.rmse),
          Num(s.max_abs),
          Num(s.p95_abs),
          Num(s.bias)};
}

void WriteValidation(csv::Writer& w, const CalibrationDocument& d) {
  w.Section("speed_reports", L::kSpeedReports);
  for (std::size_t k = 0; k < d.speed_reports.size(); ++k) {
    const SpeedFitReport& r = d.speed_reports[k];
    w.Row({Int(static_cast<std::int64_t>(k + 1)), r.source, Num(r.mach_nominal), Int(r.orders[0]),
           Int(r.orders[1]), Int(r.orders[2]), Int(r.orders[3]),
           Int(static_cast<std::int64_t>(r.n_fit)), Int(static_cast<std::int64_t>(r.n_validation)),
           Int(static_cast<std::int64_t>(r.low_denominator_fit_points))});
  }
  // Scopes: "all" (the pooled report), then the number of each speed report.
  std::vector<std::pair<std::string, const ValidationReport*>> scopes;
  if (d.validation) scopes.emplace_back("all", &*d.validation);
  for (std::size_t k = 0; k < d.speed_reports.size(); ++k) {
    scopes.emplace_back(Int(static_cast<std::int64_t>(k + 1)), &d.speed_reports[k].validation);
  }
  for (std::size_t k = 0; k < d.speed_reports.size(); ++k) {
    if (d.speed_reports[k].flagged_validation.empty()) continue;
    scopes.emplace_back(Int(static_cast<std::int64_t>(k + 1)) + " clean",
                        &d.speed_reports[k].validation_without_flagged);
  }
  w.Section("validation", L::kValidation);
  for (const auto& [scope, v] : scopes) {
    const ErrorStats* stats[] = {&v->alpha_deg, &v->beta_deg, &v->q_rel};
    for (std::size_t q = 0; q < 3; ++q) {
      std::vector<std::string> row = {scope, std::string(export_format::kQuantities[q]),
                                      Int(static_cast<std::int64_t>(v->n_points)),
                                      Num(v->bin_width_deg)};
      for (auto& f : Stats(*stats[q])) row.push_back(std::move(f));
      w.Row(row);
    }
  }
  w.Section("validation_bins", L::kValidationBins);
  for (const auto& [scope, v] : scopes) {
    for (std::size_t b = 0; b < v->bins.size(); ++b) {
      const AngleBinStats& bin = v->bins[b];
      const ErrorStats* stats[] = {&bin.alpha_deg, &bin.beta_deg, &bin.q_rel};
      for (std::size_t q = 0; q < 3; ++q) {
        std::vector<std::string> row = {scope,
                                        Int(static_cast<std::int64_t>(b + 1)),
                                        Num(bin.alpha_lo_deg),
                                        Num(bin.alpha_hi_deg),
                                        Num(bin.beta_lo_deg),
                                        Num(bin.beta_hi_deg),
                                        std::string(export_format::kQuantities[q])};
        for (auto& f : Stats(*stats[q])) row.push_back(std::move(f));
        w.Row(row);
      }
    }
  }
}

}  // namespace

std::string WriteCalibrationCsv(const CalibrationDocument& d) {
  csv::Writer w;
  w.Row({std::string(L::kFormat), std::string(L::kFormatVersion)});
  w.Line("# probecal calibration export; layout and evaluation formula: docs/export-formats.md");
  WriteMetadata(w, d);
  WriteSpeeds(w, d.calibration);
  WritePolynomial(w, d.calibration);
  WriteLocal(w, d.calibration);
  WriteValidation(w, d);
  w.Section("warnings", L::kWarnings);
  for (std::size_t k = 0; k < d.warnings.size(); ++k) {
    w.Row({Int(static_cast<std::int64_t>(k + 1)), d.warnings[k]});
  }
  w.Section("sources", L::kSources);
  for (std::size_t k = 0; k < d.provenance.sources.size(); ++k) {
    const SourceFile& f = d.provenance.sources[k];
    w.Row({Int(static_cast<std::int64_t>(k + 1)), f.path, f.sha256, std::to_string(f.bytes)});
  }
  w.Section("report_methods", L::kReportMethods);
  for (std::size_t k = 0; k < d.speed_reports.size(); ++k) {
    const SpeedFitReport& r = d.speed_reports[k];
    for (int j = 0; j < kSurfaceOutputCount; ++j) {
      w.Row({Int(static_cast<std::int64_t>(k + 1)), Out(j), std::string(ToString(r.methods[j])),
             Num(r.loo_rmse_poly[j]), Num(r.loo_rmse_local[j])});
    }
  }
  w.Section("flagged_points", L::kFlaggedPoints);
  for (std::size_t k = 0; k < d.speed_reports.size(); ++k) {
    const SpeedFitReport& r = d.speed_reports[k];
    for (auto [set, list] :
         {std::pair{"fit", &r.flagged_fit}, std::pair{"validation", &r.flagged_validation}}) {
      for (const FlaggedPoint& p : *list) {
        w.Row({Int(static_cast<std::int64_t>(k + 1)), set, Int(p.line), Num(p.alpha_deg),
               Num(p.beta_deg), p.quantity, Num(p.residual), Num(p.score), p.reason});
      }
    }
  }
  if (d.uncertainty) {
    const UncertaintyMap& u = *d.uncertainty;
    w.Section("uncertainty_settings", L::kUncertaintySettings);
    w.Row({"method", "monte-carlo"});
    w.Row({"draws", Int(u.draws)});
    w.Row({"seed", std::to_string(u.seed)});
    w.Row({"transducer_sigma_pa", Num(u.transducer_sigma_pa)});
    w.Section("uncertainty", L::kUncertainty);
    for (std::size_t k = 0; k < u.points.size(); ++k) {
      const UncertaintyPoint& p = u.points[k];
      w.Row({Int(static_cast<std::int64_t>(k + 1)), Num(p.alpha_deg), Num(p.beta_deg),
             Num(p.sigma_alpha_deg), Num(p.sigma_beta_deg), Num(p.sigma_speed_rel)});
    }
  }
  w.Line("");
  w.Line("[end]");
  return w.Take();
}

Status WriteCalibrationCsvFile(const CalibrationDocument& document,
                               const std::filesystem::path& path) {
  return WriteFileAtomically(path, WriteCalibrationCsv(document));
}

}  // namespace probecal::calibration
