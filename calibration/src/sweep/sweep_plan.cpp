// Sweep plan: validation, JSON reading/writing, expansion into the visiting order.
#include "probecal/calibration/sweep_plan.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

#include "probecal/core/file_io.hpp"
#include "probecal/core/flow_angles.hpp"
#include "probecal/core/json_reader.hpp"
#include "probecal/core/units.hpp"

namespace probecal::calibration {
namespace {

using json_support::Reader;
using nlohmann::json;

constexpr std::string_view kSchema = "probecal.sweep-plan";
constexpr int kVersion = 1;

Status Invalid(const std::string& what) { return MakeError(ErrorCode::kInvalidArgument, what); }

Status CheckRange(const AngleRange& r, const char* name) {
  if (!std::isfinite(r.from_deg) || !std::isfinite(r.to_deg) || !(r.step_deg > 0.0)) {
    return Invalid(std::string(name) + ": from/to must be finite and step > 0");
  }
  if (r.to_deg < r.from_deg) return Invalid(std::string(name) + ": to must be >= from");
  if ((r.to_deg - r.from_deg) / r.step_deg > 10000.0) {
    return Invalid(std::string(name) + ": more than 10000 steps");
  }
  return {};
}

Status CheckGrid(const SweepGrid& g, const char* name) {
  if (g.kind == SweepGrid::Kind::kPitchYaw) {
    if (auto ok = CheckRange(g.pitch, "pitch_deg"); !ok) return ok;
    return CheckRange(g.yaw, "yaw_deg");
  }
  if (g.cone_deg.empty()) return Invalid(std::string(name) + ": cone_deg is empty");
  for (double c : g.cone_deg) {
    if (!(c >= 0.0 && c < 80.0)) return Invalid(std::string(name) + ": cone must be in [0, 80)");
  }
  if (!(g.roll_step_deg > 0.0 && g.roll_step_deg <= 180.0)) {
    return Invalid(std::string(name) + ": roll_step_deg must be in (0, 180]");
  }
  return {};
}

Result<AngleRange> RangeJson(const Reader& rd, const json& j, const std::string& path) {
  if (auto ok = rd.OnlyKnown(j, path, {"from", "to", "step"}); !ok)
    return std::unexpected(ok.error());
  AngleRange r;
  auto from = rd.Number(j, path, "from");
  auto to = rd.Number(j, path, "to");
  auto step = rd.Number(j, path, "step");
  if (!from) return std::unexpected(from.error());
  if (!to) return std::unexpected(to.error());
  if (!step) return std::unexpected(step.error());
  r.from_deg = *from;
  r.to_deg = *to;
  r.step_deg = *step;
  return r;
}

Result<SweepGrid> GridJson(const Reader& rd, const json& j, const std::string& path) {
  if (auto ok = rd.OnlyKnown(j, path, {"pitch_deg", "yaw_deg", "cone_deg", "roll_step_deg"}); !ok) {
    return std::unexpected(ok.error());
  }
  SweepGrid g;
  if (j.contains("cone_deg")) {
    g.kind = SweepGrid::Kind::kConeRoll;
    auto cones = rd.Numbers(j, path, "cone_deg");
    if (!cones) return std::unexpected(cones.error());
    g.cone_deg = *cones;
    auto roll = rd.OptionalNumber(j, path, "roll_step_deg", g.roll_step_deg);
    if (!roll) return std::unexpected(roll.error());
    g.roll_step_deg = *roll;
    return g;
  }
  auto p = rd.Member(j, path, "pitch_deg");
  auto y = rd.Member(j, path, "yaw_deg");
  if (!p) return std::unexpected(p.error());
  if (!y) return std::unexpected(y.error());
  auto pr = RangeJson(rd, **p, path + ".pitch_deg");
  auto yr = RangeJson(rd, **y, path + ".yaw_deg");
  if (!pr) return std::unexpected(pr.error());
  if (!yr) return std::unexpected(yr.error());
  g.pitch = *pr;
  g.yaw = *yr;
  return g;
}

#define PROBECAL_TRY(expr)                                            \
  do {                                                                \
    if (auto ok_ = (expr); !ok_) return std::unexpected(ok_.error()); \
  } while (false)

Status Policies(const Reader& rd, const json& doc, SweepPlan& p) {
  if (doc.contains("settle")) {
    const json& s = doc["settle"];
    PROBECAL_TRY(rd.OnlyKnown(s, "settle", {"mode", "time_s", "window_s", "tolerance", "max_s"}));
    const std::string mode = rd.OptionalString(s, "mode");
    if (mode == "steady") {
      p.settle.mode = SettlePolicy::Mode::kSteady;
    } else if (!mode.empty() && mode != "fixed") {
      return rd.Fail("settle.mode", "expected \"fixed\" or \"steady\"");
    }
    PROBECAL_TRY(rd.Read(s, "settle", "time_s", p.settle.time_s));
    PROBECAL_TRY(rd.Read(s, "settle", "window_s", p.settle.window_s));
    PROBECAL_TRY(rd.Read(s, "settle", "tolerance", p.settle.tolerance_fraction));
    PROBECAL_TRY(rd.Read(s, "settle", "max_s", p.settle.max_s));
  }
  if (doc.contains("dwell")) {
    const json& d = doc["dwell"];
    PROBECAL_TRY(
        rd.OnlyKnown(d, "dwell", {"mode", "time_s", "target_sem", "min_s", "max_s", "chunk_s"}));
    const std::string mode = rd.OptionalString(d, "mode");
    if (mode == "adaptive") {
      p.dwell.mode = DwellPolicy::Mode::kAdaptive;
    } else if (!mode.empty() && mode != "fixed") {
      return rd.Fail("dwell.mode", "expected \"fixed\" or \"adaptive\"");
    }
    PROBECAL_TRY(rd.Read(d, "dwell", "time_s", p.dwell.time_s));
    PROBECAL_TRY(rd.Read(d, "dwell", "target_sem", p.dwell.target_sem));
    PROBECAL_TRY(rd.Read(d, "dwell", "min_s", p.dwell.min_s));
    PROBECAL_TRY(rd.Read(d, "dwell", "max_s", p.dwell.max_s));
    PROBECAL_TRY(rd.Read(d, "dwell", "chunk_s", p.dwell.chunk_s));
  }
  if (doc.contains("tunnel")) {
    const json& t = doc["tunnel"];
    PROBECAL_TRY(rd.OnlyKnown(
        t, "tunnel", {"target_q_pa", "tolerance", "window", "required", "reading_s", "timeout_s"}));
    if (t.contains("target_q_pa")) {
      auto q = rd.Number(t, "tunnel", "target_q_pa");
      if (!q) return std::unexpected(q.error());
      p.tunnel.target_q_pa = *q;
    }
    PROBECAL_TRY(rd.Read(t, "tunnel", "tolerance", p.tunnel.tolerance_fraction));
    PROBECAL_TRY(rd.Read(t, "tunnel", "window", p.tunnel.window));
    PROBECAL_TRY(rd.Read(t, "tunnel", "required", p.tunnel.required));
    PROBECAL_TRY(rd.Read(t, "tunnel", "reading_s", p.tunnel.reading_s));
    PROBECAL_TRY(rd.Read(t, "tunnel", "timeout_s", p.tunnel.timeout_s));
  }
  if (doc.contains("zero")) {
    const json& z = doc["zero"];
    PROBECAL_TRY(rd.OnlyKnown(z, "zero", {"before", "after", "time_s"}));
    PROBECAL_TRY(rd.Read(z, "zero", "before", p.zero.before));
    PROBECAL_TRY(rd.Read(z, "zero", "after", p.zero.after));
    PROBECAL_TRY(rd.Read(z, "zero", "time_s", p.zero.time_s));
  }
  return {};
}

json GridToJson(const SweepGrid& g) {
  if (g.kind == SweepGrid::Kind::kConeRoll) {
    return {{"cone_deg", g.cone_deg}, {"roll_step_deg", g.roll_step_deg}};
  }
  auto range = [](const AngleRange& r) {
    return json{{"from", r.from_deg}, {"to", r.to_deg}, {"step", r.step_deg}};
  };
  return {{"pitch_deg", range(g.pitch)}, {"yaw_deg", range(g.yaw)}};
}

}  // namespace

std::vector<double> AngleRange::Values() const {
  std::vector<double> out;
  const auto n = static_cast<int>(std::floor((to_deg - from_deg) / step_deg + 1e-3));
  for (int i = 0; i <= n; ++i) out.push_back(from_deg + i * step_deg);
  return out;
}

Status SweepPlan::Validate() const {
  if (auto ok = CheckGrid(grid, "grid"); !ok) return ok;
  if (validation) {
    if (auto ok = CheckGrid(*validation, "validation"); !ok) return ok;
  }
  if (!(settle.time_s >= 0.0 && settle.window_s > 0.0 && settle.tolerance_fraction > 0.0 &&
        settle.max_s >= settle.time_s)) {
    return Invalid("settle: need time_s >= 0, window_s > 0, tolerance > 0, max_s >= time_s");
  }
  if (dwell.mode == DwellPolicy::Mode::kFixed && !(dwell.time_s > 0.0)) {
    return Invalid("dwell.time_s must be > 0");
  }
  if (dwell.mode == DwellPolicy::Mode::kAdaptive &&
      !(dwell.target_sem > 0.0 && dwell.chunk_s > 0.0 && dwell.min_s > 0.0 &&
        dwell.max_s >= dwell.min_s)) {
    return Invalid("dwell: adaptive needs target_sem > 0, chunk_s > 0, 0 < min_s <= max_s");
  }
  if (repeats < 0 || repeats > 100) return Invalid("repeats must be in 0..100");
  if (reference_every < 0) return Invalid("reference_every must be >= 0");
  if (tunnel.target_q_pa && !(*tunnel.target_q_pa > 0.0)) {
    return Invalid("tunnel.target_q_pa must be > 0");
  }
  if (!(tunnel.tolerance_fraction > 0.0) || tunnel.window < 1 || tunnel.required < 1 ||
      tunnel.required > tunnel.window || !(tunnel.reading_s > 0.0) || !(tunnel.timeout_s > 0.0)) {
    return Invalid("tunnel: need tolerance > 0, 1 <= required <= window, reading_s, timeout_s > 0");
  }
  if (!(zero.time_s > 0.0)) return Invalid("zero.time_s must be > 0");
  return {};
}

Result<SweepPlan> ParseSweepPlan(std::string_view bytes, std::string_view source) {
  const Reader rd{std::string(source)};
  auto parsed = rd.ParseDocument(bytes, kSchema, kVersion, "sweep plan");
  if (!parsed) return std::unexpected(parsed.error());
  const json& doc = *parsed;
  PROBECAL_TRY(
      rd.OnlyKnown(doc, "",
                   {"schema", "schema_version", "name", "grid", "order", "outer", "settle", "dwell",
                    "repeats", "reverse_pass", "reference_every", "validation", "tunnel", "zero"}));
  SweepPlan p;
  p.name = rd.OptionalString(doc, "name");
  auto gj = rd.Member(doc, "", "grid");
  if (!gj) return std::unexpected(gj.error());
  auto grid = GridJson(rd, **gj, "grid");
  if (!grid) return std::unexpected(grid.error());
  p.grid = *grid;
  if (doc.contains("validation")) {
    auto v = GridJson(rd, doc["validation"], "validation");
    if (!v) return std::unexpected(v.error());
    p.validation = *v;
  }
  const std::string order = rd.OptionalString(doc, "order");
  if (order == "raster") {
    p.order = PointOrder::kRaster;
  } else if (!order.empty() && order != "serpentine") {
    return rd.Fail("order", "expected \"serpentine\" or \"raster\"");
  }
  const std::string outer = rd.OptionalString(doc, "outer");
  if (outer == "pitch") {
    p.yaw_outer = false;
  } else if (!outer.empty() && outer != "yaw") {
    return rd.Fail("outer", "expected \"yaw\" or \"pitch\"");
  }
  PROBECAL_TRY(rd.Read(doc, "", "repeats", p.repeats));
  PROBECAL_TRY(rd.Read(doc, "", "reverse_pass", p.reverse_pass));
  PROBECAL_TRY(rd.Read(doc, "", "reference_every", p.reference_every));
  PROBECAL_TRY(Policies(rd, doc, p));
  if (auto ok = p.Validate(); !ok) {
    Error e = ok.error();
    e.file = std::string(source);
    return std::unexpected(e);
  }
  return p;
}

Result<SweepPlan> ReadSweepPlan(const std::filesystem::path& path) {
  auto bytes = ReadFileBytes(path, kMaxJsonDocumentBytes);
  if (!bytes) return std::unexpected(bytes.error());
  return ParseSweepPlan(*bytes, path.string());
}

std::string WriteSweepPlan(const SweepPlan& p) {
  json doc = {
      {"schema", kSchema},
      {"schema_version", kVersion},
      {"name", p.name},
      {"grid", GridToJson(p.grid)},
      {"order", p.order == PointOrder::kRaster ? "raster" : "serpentine"},
      {"outer", p.yaw_outer ? "yaw" : "pitch"},
      {"settle",
       {{"mode", p.settle.mode == SettlePolicy::Mode::kSteady ? "steady" : "fixed"},
        {"time_s", p.settle.time_s},
        {"window_s", p.settle.window_s},
        {"tolerance", p.settle.tolerance_fraction},
        {"max_s", p.settle.max_s}}},
      {"dwell",
       {{"mode", p.dwell.mode == DwellPolicy::Mode::kAdaptive ? "adaptive" : "fixed"},
        {"time_s", p.dwell.time_s},
        {"target_sem", p.dwell.target_sem},
        {"min_s", p.dwell.min_s},
        {"max_s", p.dwell.max_s},
        {"chunk_s", p.dwell.chunk_s}}},
      {"repeats", p.repeats},
      {"reverse_pass", p.reverse_pass},
      {"reference_every", p.reference_every},
      {"tunnel",
       {{"tolerance", p.tunnel.tolerance_fraction},
        {"window", p.tunnel.window},
        {"required", p.tunnel.required},
        {"reading_s", p.tunnel.reading_s},
        {"timeout_s", p.tunnel.timeout_s}}},
      {"zero", {{"before", p.zero.before}, {"after", p.zero.after}, {"time_s", p.zero.time_s}}}};
  if (p.tunnel.target_q_pa) doc["tunnel"]["target_q_pa"] = *p.tunnel.target_q_pa;
  if (p.validation) doc["validation"] = GridToJson(*p.validation);
  return doc.dump(2) + "\n";
}

}  // namespace probecal::calibration
