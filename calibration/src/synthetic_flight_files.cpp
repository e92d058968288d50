// A synthetic flight with the calibration of its probe (synthetic_flight_files.hpp).
#include "probecal/calibration/synthetic_flight_files.hpp"

#include <system_error>

#include "probecal/calibration/model_calibration.hpp"
#include "probecal/core/file_io.hpp"
#include "probecal/core/potential_flow_probe.hpp"

namespace probecal::calibration {

Result<FitResult> CalibrateSimulatedProbe(const sim::FlightSimulationOptions& options) {
  if (options.probe.model) {
    return MakeError(ErrorCode::kUnsupported,
                     "a custom probe model: calibrate it with CalibrateProbeModel");
  }
  const HemisphereProbeModel hemisphere(options.probe.hole_angle_deg);
  ModelCalibrationOptions mc;
  mc.max_angle_deg = 24.0;
  mc.step_deg = 2.0;
  mc.speeds_m_s = {12.0, 17.0, 22.0, 27.0};
  mc.serial = "SIM-hemisphere";
  // Polynomial surfaces, as the flight-chain studies of issue 24 were measured with: a
  // simulated flight is applied at 1 kHz, where the local surfaces' solve per sample costs
  // seconds (docs/PERFORMANCE.md); the model's surfaces are smooth, so little is lost.
  mc.fit.method = SurfaceMethod::kPolynomial;
  return CalibrateProbeModel(
      [&](double a, double b, double q) { return hemisphere.PressuresDeg(a, b, q, 0.0); }, mc);
}

Result<FitResult> WriteSyntheticFlightFiles(const sim::SyntheticFlight& flight,
                                            const std::filesystem::path& dir,
                                            const Provenance& provenance,
                                            const sim::SyntheticFlightFiles& names) {
  auto fit = CalibrateSimulatedProbe(flight.options);
  if (!fit) return std::unexpected(fit.error());
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    return std::unexpected(
        Error{ErrorCode::kIo, "cannot create the folder: " + ec.message(), dir.string(), 0, -1});
  }
  const CalibrationDocument doc = MakeDocument(*fit, provenance);
  if (auto ok = WriteFileAtomically(dir / names.calibration, WriteCalibrationJson(doc)); !ok) {
    return std::unexpected(ok.error());
  }
  if (auto ok = sim::WriteSyntheticFlight(flight, dir, names); !ok) {
    return std::unexpected(ok.error());
  }
  return fit;
}

}  // namespace probecal::calibration
