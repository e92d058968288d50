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

json SpeedReportToJson(const SpeedFitReport& r) {
  return json{{"source", r.source},
              {"mach_nominal", Num(r.mach_nominal)},
              {"orders", OrdersToJson(r.orders)},
              {"n_fit", r.n_fit},
              {"n_validation", r.n_validation},
              {"low_denominator_fit_points", r.low_denominator_fit_points},
              {"validation", ValidationToJson(r.validation)}};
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
  return r;
}

}  // namespace probecal::calibration::report_json
