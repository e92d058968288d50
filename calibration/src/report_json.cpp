#include "report_json.hpp"

namespace probecal::calibration::report_json {

using json_support::Num;
using nlohmann::json;

json StatsToJson(const ErrorStats& s) {
  return json{{"n", s.n},
              {"invalid", s.invalid},
              {"rmse", Num(s.rmse)},
              {"max", Num(s.max_abs)},
              {"p95", Num(s.p95_abs)},
              {"bias", Num(s.bias)}};
}

json ValidationToJson(const ValidationReport& r) {
  json bins = json::array();
  for (const auto& b : r.bins) {
    bins.push_back(json{{"alpha_deg_range", {b.alpha_lo_deg, b.alpha_hi_deg}},
                        {"beta_deg_range", {b.beta_lo_deg, b.beta_hi_deg}},
                        {"alpha_deg", StatsToJson(b.alpha_deg)},
                        {"beta_deg", StatsToJson(b.beta_deg)},
                        {"q_rel", StatsToJson(b.q_rel)}});
  }
  return json{{"n_points", r.n_points},
              {"alpha_deg", StatsToJson(r.alpha_deg)},
              {"beta_deg", StatsToJson(r.beta_deg)},
              {"q_rel", StatsToJson(r.q_rel)},
              {"bin_width_deg", r.bin_width_deg},
              {"bins", bins}};
}

json OrdersToJson(const std::array<int, kSurfaceOutputCount>& orders) {
  json j = json::object();
  for (int k = 0; k < kSurfaceOutputCount; ++k) j[std::string(OutputName(k))] = orders[k];
  return j;
}

json FlaggedToJson(const std::vector<FlaggedPoint>& points) {
  json out = json::array();
  for (const FlaggedPoint& p : points) {
    out.push_back(json{{"line", p.line},
                       {"alpha_deg", Num(p.alpha_deg)},
                       {"beta_deg", Num(p.beta_deg)},
                       {"quantity", p.quantity},
                       {"residual", Num(p.residual)},
                       {"robust_sigma", Num(p.score)},
                       {"reason", p.reason}});
  }
  return out;
}

json SpeedReportToJson(const SpeedFitReport& r) {
  json methods = json::object(), loo = json::object();
  for (int k = 0; k < kSurfaceOutputCount; ++k) {
    const std::string name(OutputName(k));
    methods[name] = std::string(ToString(r.methods[k]));
    loo[name] = {{"poly", Num(r.loo_rmse_poly[k])}, {"local", Num(r.loo_rmse_local[k])}};
  }
  return json{{"source", r.source},
              {"mach_nominal", Num(r.mach_nominal)},
              {"orders", OrdersToJson(r.orders)},
              {"methods", methods},
              {"leave_one_out_rmse", loo},
              {"n_fit", r.n_fit},
              {"n_validation", r.n_validation},
              {"low_denominator_fit_points", r.low_denominator_fit_points},
              {"flagged_fit_points", FlaggedToJson(r.flagged_fit)},
              {"flagged_validation_points", FlaggedToJson(r.flagged_validation)},
              {"validation", ValidationToJson(r.validation)},
              {"validation_without_flagged", ValidationToJson(r.validation_without_flagged)}};
}

Result<ErrorStats> StatsFromJson(const json_support::Reader& rd, const json& j,
                                 const std::string& path) {
  ErrorStats s;
  auto n = rd.Integer(j, path, "n");
  auto rmse = rd.Number(j, path, "rmse");
  auto mx = rd.Number(j, path, "max");
  auto p95 = rd.Number(j, path, "p95");
  if (!n) return std::unexpected(n.error());
  if (!rmse) return std::unexpected(rmse.error());
  if (!mx) return std::unexpected(mx.error());
  if (!p95) return std::unexpected(p95.error());
  s.n = static_cast<std::size_t>(std::max(*n, 0));
  s.rmse = *rmse;
  s.max_abs = *mx;
  s.p95_abs = *p95;
  if (auto bias = rd.OptionalNumber(j, path, "bias", kNotAvailable)) s.bias = *bias;
  if (j.contains("invalid") && j["invalid"].is_number_unsigned()) {
    s.invalid = j["invalid"].get<std::size_t>();
  }
  return s;
}

Result<ValidationReport> ValidationFromJson(const json_support::Reader& rd, const json& j,
                                            const std::string& path) {
  ValidationReport r;
  auto n = rd.Integer(j, path, "n_points");
  if (!n) return std::unexpected(n.error());
  r.n_points = static_cast<std::size_t>(std::max(*n, 0));
  for (auto [member, key] : {std::pair{&r.alpha_deg, "alpha_deg"},
                             std::pair{&r.beta_deg, "beta_deg"}, std::pair{&r.q_rel, "q_rel"}}) {
    auto m = rd.Member(j, path, key);
    if (!m) return std::unexpected(m.error());
    auto s = StatsFromJson(rd, **m, path + "." + key);
    if (!s) return std::unexpected(s.error());
    *member = *s;
  }
  if (auto w = rd.OptionalNumber(j, path, "bin_width_deg", 5.0)) r.bin_width_deg = *w;
  if (!j.contains("bins")) return r;
  const json& bins = j["bins"];
  if (!bins.is_array()) return rd.Fail(path + ".bins", "expected an array");
  for (std::size_t k = 0; k < bins.size(); ++k) {
    const std::string bp = path + ".bins[" + std::to_string(k) + "]";
    AngleBinStats b;
    auto ar = rd.Numbers(bins[k], bp, "alpha_deg_range");
    auto br = rd.Numbers(bins[k], bp, "beta_deg_range");
    if (!ar) return std::unexpected(ar.error());
    if (!br) return std::unexpected(br.error());
    if (ar->size() != 2 || br->size() != 2) return rd.Fail(bp, "ranges need two values");
    b.alpha_lo_deg = (*ar)[0];
    b.alpha_hi_deg = (*ar)[1];
    b.beta_lo_deg = (*br)[0];
    b.beta_hi_deg = (*br)[1];
    for (auto [member, key] : {std::pair{&b.alpha_deg, "alpha_deg"},
                               std::pair{&b.beta_deg, "beta_deg"}, std::pair{&b.q_rel, "q_rel"}}) {
      auto m = rd.Member(bins[k], bp, key);
      if (!m) return std::unexpected(m.error());
      auto st = StatsFromJson(rd, **m, bp + "." + key);
      if (!st) return std::unexpected(st.error());
      *member = *st;
    }
    r.bins.push_back(b);
  }
  return r;
}

Result<SpeedFitReport> SpeedReportFromJson(const json_support::Reader& rd, const json& j,
                                           const std::string& path) {
  SpeedFitReport r;
  r.source = rd.OptionalString(j, "source");
  auto mach = rd.Number(j, path, "mach_nominal");
  auto n_fit = rd.Integer(j, path, "n_fit");
  auto n_val = rd.Integer(j, path, "n_validation");
  auto orders = rd.Member(j, path, "orders");
  auto val = rd.Member(j, path, "validation");
  if (!mach) return std::unexpected(mach.error());
  if (!n_fit) return std::unexpected(n_fit.error());
  if (!n_val) return std::unexpected(n_val.error());
  if (!orders) return std::unexpected(orders.error());
  if (!val) return std::unexpected(val.error());
  r.mach_nominal = *mach;
  r.n_fit = static_cast<std::size_t>(std::max(*n_fit, 0));
  r.n_validation = static_cast<std::size_t>(std::max(*n_val, 0));
  for (int k = 0; k < kSurfaceOutputCount; ++k) {
    const std::string name(OutputName(k));
    auto o = rd.Integer(**orders, path + ".orders", name.c_str());
    if (!o) return std::unexpected(o.error());
    r.orders[k] = *o;
  }
  if (j.contains("low_denominator_fit_points") &&
      j["low_denominator_fit_points"].is_number_unsigned()) {
    r.low_denominator_fit_points = j["low_denominator_fit_points"].get<std::size_t>();
  }
  auto v = ValidationFromJson(rd, **val, path + ".validation");
  if (!v) return std::unexpected(v.error());
  r.validation = std::move(*v);
  r.validation_without_flagged = r.validation;
  if (j.contains("validation_without_flagged")) {
    auto c = ValidationFromJson(rd, j["validation_without_flagged"],
                                path + ".validation_without_flagged");
    if (!c) return std::unexpected(c.error());
    r.validation_without_flagged = std::move(*c);
  }
  r.loo_rmse_poly.fill(kNotAvailable);
  r.loo_rmse_local.fill(kNotAvailable);
  if (j.contains("leave_one_out_rmse")) {
    const json& loo = j["leave_one_out_rmse"];
    for (int k = 0; k < kSurfaceOutputCount; ++k) {
      const std::string name(OutputName(k));
      const std::string lp = path + ".leave_one_out_rmse." + name;
      if (!loo.contains(name)) return rd.Fail(lp, "missing");
      for (auto [slot, key] :
           {std::pair{&r.loo_rmse_poly[k], "poly"}, std::pair{&r.loo_rmse_local[k], "local"}}) {
        auto v = rd.OptionalNumber(loo[name], lp, key, kNotAvailable);
        if (!v) return std::unexpected(v.error());
        *slot = *v;
      }
    }
  }
  r.methods.fill(SurfaceMethod::kPolynomial);
  if (j.contains("methods")) {
    for (int k = 0; k < kSurfaceOutputCount; ++k) {
      const std::string name(OutputName(k));
      auto text = rd.String(j["methods"], path + ".methods", name.c_str());
      if (!text) return std::unexpected(text.error());
      auto m = ParseSurfaceMethod(*text);
      if (!m) return rd.Fail(path + ".methods." + name, m.error().message);
      r.methods[k] = *m;
    }
  }
  for (auto [list, key] : {std::pair{&r.flagged_fit, "flagged_fit_points"},
                           std::pair{&r.flagged_validation, "flagged_validation_points"}}) {
    if (!j.contains(key)) continue;
    const json& a = j[key];
    const std::string ap = path + "." + key;
    if (!a.is_array()) return rd.Fail(ap, "expected an array");
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::string pp = ap + "[" + std::to_string(i) + "]";
      auto line = rd.Integer(a[i], pp, "line");
      auto al = rd.Number(a[i], pp, "alpha_deg");
      auto be = rd.Number(a[i], pp, "beta_deg");
      auto res = rd.Number(a[i], pp, "residual");
      auto sig = rd.Number(a[i], pp, "robust_sigma");
      auto why = rd.String(a[i], pp, "reason");
      for (const auto* e : {&al, &be, &res, &sig}) {
        if (!*e) return std::unexpected(e->error());
      }
      if (!line) return std::unexpected(line.error());
      if (!why) return std::unexpected(why.error());
      list->push_back(
          {*line, r.source, *al, *be, rd.OptionalString(a[i], "quantity"), *res, *sig, *why});
    }
  }
  return r;
}

}  // namespace probecal::calibration::report_json
