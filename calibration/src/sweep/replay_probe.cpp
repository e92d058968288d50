#include "probecal/calibration/replay_probe.hpp"

#include "probecal/calibration/pcf_reader.hpp"
#include "probecal/core/flow_angles.hpp"
#include "probecal/core/probe.hpp"
#include "probecal/core/units.hpp"

namespace probecal::calibration {

Result<std::shared_ptr<const traverse::ProbeModel>> ReplayProbeFromPcf(
    const std::filesystem::path& path) {
  auto pcf = ReadPcfFile(path);
  if (!pcf) return std::unexpected(pcf.error());
  const PortMap ports = PortMap::AeroprobeStandard();
  std::vector<traverse::ReplayPoint> points;
  for (const PcfPoint& p : pcf->calibration) {
    if (!(p.total_pa > 0.0)) {
      return std::unexpected(
          Error{ErrorCode::kParse, "the reference Pt is not positive", path.string(), p.line, -1});
    }
    const FlowAngles a =
        FlowAnglesFromConeRoll(ConeRoll{units::DegToRad(p.cone_deg), units::DegToRad(p.roll_deg)});
    auto c = [&](int hole) { return p.port_pa[static_cast<std::size_t>(hole - 1)] / p.total_pa; };
    points.push_back({units::RadToDeg(a.alpha_rad), units::RadToDeg(a.beta_rad),
                      HolePressures{c(ports.centre), c(ports.right), c(ports.left), c(ports.down),
                                    c(ports.up)}});
  }
  auto probe = traverse::CalibrationReplayProbe::FromPoints(
      points, pcf->serial.empty() ? path.string() : "PCF " + pcf->serial);
  if (!probe) return std::unexpected(probe.error());
  return std::shared_ptr<const traverse::ProbeModel>(std::move(*probe));
}

}  // namespace probecal::calibration
