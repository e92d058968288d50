#include "probecal/core/validation.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <utility>

#include "probecal/core/statistics.hpp"

namespace probecal {

ErrorStats ErrorStats::FromErrors(std::span<const double> errors) {
  ErrorStats s;
  std::vector<double> finite, abs_err;
  for (double e : errors) {
    if (std::isfinite(e)) {
      finite.push_back(e);
      abs_err.push_back(std::abs(e));
    } else {
      ++s.invalid;
    }
  }
  s.n = finite.size();
  if (finite.empty()) return s;
  s.rmse = stats::RootMeanSquare(finite);
  s.max_abs = *std::ranges::max_element(abs_err);
  s.p95_abs = stats::Percentile(abs_err, 0.95);
  double sum = 0.0;
  for (double e : finite) sum += e;
  s.bias = sum / static_cast<double>(finite.size());
  return s;
}

ValidationReport BuildValidationReport(const ValidationTruth& truth, const FlowSolution& est,
                                       double bin_width_deg) {
  ValidationReport r;
  const std::size_t n = truth.alpha_deg.size();
  r.n_points = n;
  r.bin_width_deg = bin_width_deg;
  std::vector<double> ea(n), eb(n), eq(n);
  for (std::size_t i = 0; i < n; ++i) {
    ea[i] = est.alpha_deg[i] - truth.alpha_deg[i];
    eb[i] = est.beta_deg[i] - truth.beta_deg[i];
    eq[i] = est.dynamic_pressure[i] / truth.dynamic_pressure[i] - 1.0;
  }
  r.alpha_deg = ErrorStats::FromErrors(ea);
  r.beta_deg = ErrorStats::FromErrors(eb);
  r.q_rel = ErrorStats::FromErrors(eq);
  if (!(bin_width_deg > 0.0)) return r;
  std::map<std::pair<long, long>, std::vector<std::size_t>> bins;
  for (std::size_t i = 0; i < n; ++i) {
    const auto ka = static_cast<long>(std::floor(truth.alpha_deg[i] / bin_width_deg));
    const auto kb = static_cast<long>(std::floor(truth.beta_deg[i] / bin_width_deg));
    bins[{ka, kb}].push_back(i);
  }
  for (const auto& [key, members] : bins) {
    AngleBinStats b;
    b.alpha_lo_deg = static_cast<double>(key.first) * bin_width_deg;
    b.alpha_hi_deg = b.alpha_lo_deg + bin_width_deg;
    b.beta_lo_deg = static_cast<double>(key.second) * bin_width_deg;
    b.beta_hi_deg = b.beta_lo_deg + bin_width_deg;
    std::vector<double> ba, bb, bq;
    for (std::size_t i : members) {
      ba.push_back(ea[i]);
      bb.push_back(eb[i]);
      bq.push_back(eq[i]);
    }
    b.alpha_deg = ErrorStats::FromErrors(ba);
    b.beta_deg = ErrorStats::FromErrors(bb);
    b.q_rel = ErrorStats::FromErrors(bq);
    r.bins.push_back(b);
  }
  return r;
}

Result<AcceptanceGate> AcceptanceGate::Parse(std::string_view spec) {
  AcceptanceGate gate;
  while (!spec.empty()) {
    const std::size_t comma = spec.find(',');
    const std::string_view item = spec.substr(0, comma);
    spec = comma == std::string_view::npos ? std::string_view{} : spec.substr(comma + 1);
    if (item.empty()) continue;
    const std::size_t eq = item.find('=');
    if (eq == std::string_view::npos) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "gate: '" + std::string(item) + "' is not key=value");
    }
    const std::string_view key = item.substr(0, eq);
    const std::string_view text = item.substr(eq + 1);
    double value = 0.0;
    const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc{} || ptr != text.data() + text.size() || !(value >= 0.0)) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "gate: '" + std::string(text) + "' is not a non-negative number");
    }
    std::optional<double>* limit = nullptr;
    if (key == "alpha_rmse") limit = &gate.alpha_rmse_deg;
    if (key == "beta_rmse") limit = &gate.beta_rmse_deg;
    if (key == "alpha_max") limit = &gate.alpha_max_deg;
    if (key == "beta_max") limit = &gate.beta_max_deg;
    if (key == "q_rel_rmse") limit = &gate.q_rel_rmse;
    if (key == "q_rel_max") limit = &gate.q_rel_max;
    if (limit != nullptr) {
      *limit = value;
    } else if (key == "max_invalid") {
      if (!(value == std::floor(value) && value <= 1e15)) {
        return MakeError(ErrorCode::kInvalidArgument,
                         "gate: max_invalid must be a whole number of points");
      }
      gate.max_invalid = static_cast<std::size_t>(value);
    } else {
      return MakeError(ErrorCode::kInvalidArgument,
                       "gate: unknown limit '" + std::string(key) +
                           "' (alpha_rmse, beta_rmse, alpha_max, beta_max, q_rel_rmse, q_rel_max, "
                           "max_invalid)");
    }
  }
  return gate;
}

bool AcceptanceGate::empty() const {
  return !alpha_rmse_deg && !beta_rmse_deg && !alpha_max_deg && !beta_max_deg && !q_rel_rmse &&
         !q_rel_max && !max_invalid;
}

GateVerdict EvaluateGate(const AcceptanceGate& gate, const ValidationReport& r) {
  GateVerdict v;
  auto check = [&](const std::optional<double>& limit, double value, const char* what) {
    if (!limit) return;
    // NaN (no finite point) fails a limit rather than passing it.
    if (!(value <= *limit)) {
      v.passed = false;
      v.failures.push_back(std::string(what) + " " + std::to_string(value) + " > limit " +
                           std::to_string(*limit));
    }
  };
  check(gate.alpha_rmse_deg, r.alpha_deg.rmse, "alpha RMSE [deg]");
  check(gate.beta_rmse_deg, r.beta_deg.rmse, "beta RMSE [deg]");
  check(gate.alpha_max_deg, r.alpha_deg.max_abs, "alpha max |error| [deg]");
  check(gate.beta_max_deg, r.beta_deg.max_abs, "beta max |error| [deg]");
  check(gate.q_rel_rmse, r.q_rel.rmse, "q relative RMSE");
  check(gate.q_rel_max, r.q_rel.max_abs, "q relative max |error|");
  if (gate.max_invalid) {
    const std::size_t invalid =
        std::max({r.alpha_deg.invalid, r.beta_deg.invalid, r.q_rel.invalid});
    if (invalid > *gate.max_invalid) {
      v.passed = false;
      v.failures.push_back("unresolved points " + std::to_string(invalid) + " > limit " +
                           std::to_string(*gate.max_invalid));
    }
  }
  return v;
}

}  // namespace probecal
