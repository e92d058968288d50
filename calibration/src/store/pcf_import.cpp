// ImportPcfAsSweep (pcf_import.hpp): an Aeroprobe PCF file becomes a completed sweep of a probe,
// one point per row (calibration rows as grid points, then validation rows), so a factory
// calibration sits in the library next to the lab's own sweeps. Everything is converted before
// the store is touched, then written in one transaction.
#include "probecal/calibration/pcf_import.hpp"

#include <nlohmann/json.hpp>

#include <cctype>
#include <cmath>

#include "probecal/core/atmosphere.hpp"
#include "probecal/core/file_io.hpp"
#include "probecal/core/flow_angles.hpp"
#include "probecal/core/json_reader.hpp"
#include "probecal/core/units.hpp"
#include "sha256.hpp"

namespace probecal::calibration {
namespace {

using traverse::ChannelRole;

ChannelStatistics Single(double value) {
  ChannelStatistics c;
  c.mean = value;
  c.n = 1;  // one averaged reading per row; its spread is not in the file
  return c;
}

ChannelStatistics& Channel(SweepPoint& p, ChannelRole role) {
  return p.channels[static_cast<int>(role)];
}

SweepPoint PointFromRow(const PcfPoint& row, int index, PointKind kind) {
  SweepPoint p;
  p.index = index;
  p.pass = 0;
  p.kind = kind;
  p.pitch_deg = kNaN;  // a PCF gives flow angles, not stage angles
  p.yaw_deg = kNaN;
  const FlowAngles a = FlowAnglesFromConeRoll(
      ConeRoll{units::DegToRad(row.cone_deg), units::DegToRad(row.roll_deg)});
  p.alpha_deg = units::RadToDeg(a.alpha_rad);
  p.beta_deg = units::RadToDeg(a.beta_rad);
  // The PCF's hole numbers are the instrument's, i.e. the roles P1..P5.
  constexpr ChannelRole kHoles[5] = {ChannelRole::kP1, ChannelRole::kP2, ChannelRole::kP3,
                                     ChannelRole::kP4, ChannelRole::kP5};
  for (int k = 0; k < 5; ++k) Channel(p, kHoles[k]) = Single(row.port_pa[k]);
  // Gauge against the free-jet static Ps: total = Pt, static = 0, q = Pt - 0.
  Channel(p, ChannelRole::kTotal) = Single(row.total_pa);
  Channel(p, ChannelRole::kStatic) = Single(0.0);
  Channel(p, ChannelRole::kDynamic) = Single(row.total_pa);
  p.tunnel.dynamic_pa = row.total_pa;
  p.tunnel.static_abs_pa = row.static_abs_pa;
  p.tunnel.temperature_k = row.temperature_k;
  // The point's own Mach (Pt - Ps over the free-jet Ps): the library groups sweeps by it.
  if (std::isfinite(row.total_pa) && row.static_abs_pa > 0.0) {
    p.tunnel.mach = atmosphere::MachFromDynamicPressure(row.total_pa, row.static_abs_pa);
  }
  return p;
}

Result<std::string> ConditionsJson(const PcfFile& file, const SourceFile& source,
                                   const std::string& path) {
  try {
    using nlohmann::json;
    json header = json::array();
    for (const auto& [key, value] : file.header) header.push_back(json::array({key, value}));
    json j = {{"pcf",
               {{"serial", file.serial},
                {"mach_nominal", json_support::Num(file.mach_nominal)},
                {"facility", file.facility},
                {"date", file.date},
                {"port_numbering", file.port_numbering},
                {"ports", file.ports},
                {"calibration_points", file.calibration.size()},
                {"validation_points", file.validation.size()},
                {"header", header},
                {"warnings", file.warnings}}},
              {"source", {{"path", path}, {"sha256", source.sha256}, {"bytes", source.bytes}}}};
    // Bytes that are not UTF-8 (a header typed on an old PC) are replaced, never thrown on.
    return j.dump(-1, ' ', false, json::error_handler_t::replace);
  } catch (const std::exception& e) {
    return std::unexpected(Error{ErrorCode::kParse,
                                 std::string("cannot describe the file as JSON: ") + e.what(), path,
                                 0, -1});
  }
}

bool IsSha256Hex(std::string_view s) {
  if (s.size() != 64) return false;
  for (char ch : s) {
    if (!std::isxdigit(static_cast<unsigned char>(ch))) return false;
  }
  return true;
}

}  // namespace

Result<SourceFile> DescribeSourceFile(const std::filesystem::path& path) {
  auto bytes = ReadFileBytes(path);
  if (!bytes) return std::unexpected(bytes.error());
  return SourceFile{path.string(), store::Sha256Hex(*bytes), bytes->size()};
}

Result<SweepRecord> ImportPcfAsSweep(ProbeStore& store, std::int64_t probe_id, const PcfFile& file,
                                     const SourceFile& source) {
  const std::string path = source.path.empty() ? file.source : source.path;
  auto fail = [&](ErrorCode code, std::string message) {
    return std::unexpected(Error{code, std::move(message), path, 0, -1});
  };
  if (!IsSha256Hex(source.sha256)) {
    return fail(ErrorCode::kInvalidArgument,
                "import: the file's sha256 (64 hex digits) is needed to recognise a repeated "
                "import (see DescribeSourceFile)");
  }
  std::string sha = source.sha256;
  for (char& ch : sha) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (file.ports < 5) {
    return fail(ErrorCode::kUnsupported, "import: NP=" + std::to_string(file.ports) +
                                             " ports; a five-hole probe file has at least 5");
  }
  if (file.calibration.empty() && file.validation.empty()) {
    return fail(ErrorCode::kInvalidArgument, "import: the file has no points");
  }

  std::vector<SweepPoint> points;
  points.reserve(file.calibration.size() + file.validation.size());
  for (const PcfPoint& row : file.calibration) {
    points.push_back(PointFromRow(row, static_cast<int>(points.size()), PointKind::kGrid));
  }
  for (const PcfPoint& row : file.validation) {
    points.push_back(PointFromRow(row, static_cast<int>(points.size()), PointKind::kValidation));
  }
  auto conditions = ConditionsJson(file, source, path);
  if (!conditions) return std::unexpected(conditions.error());

  SweepRecord sweep;
  sweep.probe_id = probe_id;
  sweep.plan_json = nlohmann::json{{"kind", "pcf"},
                                   {"calibration_points", file.calibration.size()},
                                   {"validation_points", file.validation.size()}}
                        .dump();
  sweep.conditions_json = std::move(*conditions);
  sweep.source = "pcf:" + path;
  sweep.source_sha256 = sha;
  sweep.planned_points = static_cast<int>(points.size());
  sweep.status = SweepStatus::kComplete;

  SweepRecord stored;
  Status done = store.RunInTransaction([&]() -> Status {
    auto probe = store.GetProbe(probe_id);
    if (!probe) return std::unexpected(probe.error());
    auto existing = store.FindSweepBySource(probe_id, sha);
    if (!existing) return std::unexpected(existing.error());
    if (*existing) {
      return fail(ErrorCode::kInvalidArgument, "already imported into probe '" + probe->name +
                                                   "' as sweep " + std::to_string((*existing)->id) +
                                                   " (" + (*existing)->source + ", same sha256 " +
                                                   sha + ") in " + store.path().string() +
                                                   "; nothing was written");
    }
    auto created = store.CreateSweep(sweep);
    if (!created) return std::unexpected(created.error());
    for (const SweepPoint& p : points) {
      if (auto ok = store.CommitPoint(created->id, p, nullptr); !ok) return ok;
    }
    stored = std::move(*created);
    return {};
  });
  if (!done) return std::unexpected(done.error());
  return stored;
}

}  // namespace probecal::calibration
