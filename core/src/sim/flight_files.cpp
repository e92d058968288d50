// WriteSyntheticFlight (flight_files.hpp). Compiled only when the writers of the DataFlash and
// instruments areas are in the tree (core/src/sim/CMakeLists.txt).
#include <system_error>

#include "probecal/core/dataflash/writer.hpp"
#include "probecal/core/file_io.hpp"
#include "probecal/core/instruments/imet_xq.hpp"
#include "probecal/core/instruments/probe_daq.hpp"
#include "probecal/core/instruments/sonic.hpp"
#include "probecal/core/instruments/vn300.hpp"
#include "probecal/core/sim/flight_files.hpp"
#include "probecal/core/sim/truth_csv.hpp"

namespace probecal::sim {

Status WriteSyntheticFlight(const SyntheticFlight& flight, const std::filesystem::path& dir,
                            const SyntheticFlightFiles& names) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    return MakeError(ErrorCode::kIo, dir.string() + ": cannot create the folder: " + ec.message());
  }
  auto write = [&](const std::string& name, std::string_view bytes) -> Status {
    return WriteFileAtomically(dir / name, bytes);
  };
  instruments::ProbeDaqWriteOptions daq_options;
  daq_options.device = "synthetic probe DAQ";
  daq_options.sample_rate_hz = flight.options.sensors.probe_daq.rate_hz;
  dataflash::DataFlashWriteOptions dataflash_options;
  instruments::SonicWriteOptions sonic_options;
  sonic_options.time_format = instruments::SonicTimeFormat::kUnixSeconds;  // 1 us
  sonic_options.height_m = flight.options.sensors.sonic.height_m;
  sonic_options.site = "synthetic mast";
  if (auto s = write(names.probe_daq, instruments::WriteProbeDaqCsv(flight.probe_daq, daq_options));
      !s) {
    return s;
  }
  if (auto s = write(names.ins, instruments::EncodeVn300Binary(flight.ins)); !s) return s;
  if (auto s = write(names.autopilot,
                     dataflash::EncodeAutopilotDataFlash(flight.autopilot, dataflash_options));
      !s) {
    return s;
  }
  if (auto s = write(names.ptu, instruments::WriteImetXqLog(flight.ptu)); !s) return s;
  if (flight.sonic.size() > 0) {
    if (auto s = write(names.sonic, instruments::WriteSonicCsv(flight.sonic, sonic_options)); !s)
      return s;
  }
  if (auto s = write(names.truth, WriteTruthCsv(flight)); !s) return s;
  return write(names.config, FlightConfigJson(flight, names).dump(2) + "\n");
}

}  // namespace probecal::sim
