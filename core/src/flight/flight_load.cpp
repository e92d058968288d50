// Reading the files of a FLIGHT.json into streams (flight_process.hpp, LoadFlightStreams). Each
// reader is pure; this file adds the file names to errors and turns the readers' recoveries
// (skipped bytes, dropped rows) into notes for the report.
#include <future>
#include <string>
#include <system_error>

#include "probecal/core/dataflash/autopilot.hpp"
#include "probecal/core/dataflash/reader.hpp"
#include "probecal/core/file_buffer.hpp"
#include "probecal/core/flight/flight_process.hpp"
#include "probecal/core/instruments/imet_xq.hpp"
#include "probecal/core/instruments/probe_daq.hpp"
#include "probecal/core/instruments/sonic.hpp"
#include "probecal/core/instruments/vn300.hpp"
#include "probecal/core/ulog/ulog_autopilot.hpp"
#include "probecal/core/ulog/ulog_reader.hpp"
#include "repeated_records.hpp"

namespace probecal::flight {
namespace {

std::string Name(const std::filesystem::path& p) { return p.string(); }

template <class T>
Result<T> Named(Result<T> r, const std::filesystem::path& file) {
  if (!r) return std::unexpected(r.error().At(Name(file)));
  return r;
}

Result<AutopilotSeries> LoadAutopilot(const StreamFile& s, std::vector<std::string>& notes) {
  auto file = FileBuffer::Read(s.file);
  if (!file) return std::unexpected(file.error());
  const std::string_view bytes = file->view();
  auto log = s.format == "ulog" ? ulog::ReadULog(bytes) : dataflash::ReadDataFlash(bytes);
  if (!log) return std::unexpected(log.error().At(Name(s.file)));
  const logs::LogDiagnostics& d = log->diagnostics;
  if (d.skipped_bytes || d.truncated_tail || d.dropouts) {
    notes.push_back(Name(s.file) + ": skipped " + std::to_string(d.skipped_bytes) +
                    " corrupt bytes in " + std::to_string(d.resync_events) +
                    " places, truncated tail " + std::to_string(d.truncated_tail) +
                    " bytes, dropouts " + std::to_string(d.dropouts));
  }
  auto series =
      s.format == "ulog" ? ulog::ExtractAutopilotFromUlog(*log) : dataflash::ExtractAutopilot(*log);
  if (!series) return Named(std::move(series), s.file);
  AutopilotSeries& a = *series;
  const bool ulog = s.format == "ulog";
  auto at =
      detail::DropRepeatedRecords(ulog ? "vehicle_attitude" : "ATT", a.attitude.time_s,
                                  a.attitude.roll_deg, a.attitude.pitch_deg, a.attitude.yaw_deg);
  auto gps = detail::DropRepeatedRecords(ulog ? "vehicle_gps_position" : "GPS", a.gps.time_s,
                                         a.gps.lat_deg, a.gps.lon_deg, a.gps.alt_m, a.gps.vn,
                                         a.gps.ve, a.gps.vd, a.gps.utc_s, a.gps.status);
  auto asp = detail::DropRepeatedRecords(ulog ? "airspeed" : "ARSP", a.airspeed.time_s,
                                         a.airspeed.airspeed_mps, a.airspeed.diff_pressure_pa);
  for (const auto* r : {&at, &gps, &asp}) {
    if (!*r) return std::unexpected(r->error().At(Name(s.file)));
  }
  if (const std::size_t repeats = *at + *gps + *asp; repeats > 0) {
    notes.push_back(Name(s.file) + ": " + std::to_string(repeats) +
                    " repeated records (same time, same values) dropped");
  }
  return series;
}

Result<InsSeries> LoadIns(const StreamFile& s, std::vector<std::string>& notes) {
  auto file = FileBuffer::Read(s.file);
  if (!file) return std::unexpected(file.error());
  const std::string_view bytes = file->view();
  auto r = instruments::ReadVn300Stream(bytes);
  if (!r) return std::unexpected(r.error().At(Name(s.file)));
  if (r->crc_failures || r->skipped_bytes || r->incomplete_packets || r->truncated_tail ||
      r->duplicate_packets) {
    notes.push_back(Name(s.file) + ": " + std::to_string(r->packets) + " packets, " +
                    std::to_string(r->crc_failures) + " CRC failures, " +
                    std::to_string(r->skipped_bytes) + " skipped bytes, " +
                    std::to_string(r->incomplete_packets) + " packets without a needed field, " +
                    std::to_string(r->duplicate_packets) + " repeated packets dropped" +
                    (r->truncated_tail ? ", the capture ends mid-packet (" +
                                             std::to_string(r->truncated_tail) + " bytes)"
                                       : std::string()));
  }
  return std::move(r->ins);
}

Result<ProbeDaqSeries> LoadProbe(const ProbeDaqStream& s) {
  auto file = FileBuffer::Read(s.file);
  if (!file) return std::unexpected(file.error());
  const std::string_view bytes = file->view();
  instruments::ProbeDaqReadOptions o;
  if (s.transducers) {
    instruments::TransducerMap map;
    for (std::size_t i = 0; i < 5; ++i) {
      map.holes[i].pa_per_volt = (*s.transducers)[i].pa_per_volt;
      map.holes[i].zero_offset_v = (*s.transducers)[i].zero_offset_v;
    }
    o.transducers = map;
  }
  auto r = instruments::ReadProbeDaqFile(bytes, o);
  if (!r) return std::unexpected(r.error().At(Name(s.file)));
  if (r->units != s.units) {
    return std::unexpected(Error{ErrorCode::kInvalidArgument,
                                 "the file holds " + r->units +
                                     " but the flight configuration "
                                     "says units \"" +
                                     s.units + "\"",
                                 Name(s.file), 0, -1});
  }
  return std::move(r->series);
}

Result<PtuSeries> LoadPtu(const StreamFile& s, std::vector<std::string>& notes) {
  auto file = FileBuffer::Read(s.file);
  if (!file) return std::unexpected(file.error());
  const std::string_view bytes = file->view();
  auto r = instruments::ReadImetXqDetailed(bytes);
  if (!r) return std::unexpected(r.error().At(Name(s.file)));
  if (r->no_fix_rows) {
    notes.push_back(Name(s.file) + ": dropped " + std::to_string(r->no_fix_rows) +
                    " rows without a GPS fix");
  }
  return std::move(r->series);
}

Result<SonicSeries> LoadSonic(const StreamFile& s) {
  auto file = FileBuffer::Read(s.file);
  if (!file) return std::unexpected(file.error());
  const std::string_view bytes = file->view();
  return Named(instruments::ReadSonicCsv(bytes), s.file);
}

}  // namespace

Result<FlightStreams> LoadFlightStreams(const FlightConfig& config,
                                        const ProgressCallback& progress) {
  if (auto ok = config.Validate(); !ok) return std::unexpected(ok.error());
  FlightStreams s;
  const auto cancelled = [] { return MakeError(ErrorCode::kCancelled, "cancelled"); };
  // The probe DAQ (the largest file: a 20-minute 1 kHz table is 70 MB of text) is parsed on a
  // second thread while this one reads the others; the readers are pure, so the streams are the
  // same either way. Errors are reported in the same order as before: autopilot, INS, probe.
  std::future<Result<ProbeDaqSeries>> probe_job;
  try {
    probe_job = std::async(std::launch::async, [&config] { return LoadProbe(config.probe_daq); });
  } catch (const std::system_error&) {
    probe_job =
        std::async(std::launch::deferred, [&config] { return LoadProbe(config.probe_daq); });
  }
  if (!ReportProgress(progress, 0.0, "reading the autopilot log")) return cancelled();
  auto ap = LoadAutopilot(config.autopilot, s.notes);
  if (!ap) return std::unexpected(ap.error());
  s.autopilot = std::move(*ap);
  if (!ReportProgress(progress, 0.15, "reading the INS")) return cancelled();
  auto ins = LoadIns(config.ins, s.notes);
  if (!ins) return std::unexpected(ins.error());
  s.ins = std::move(*ins);
  if (config.ptu.present()) {
    if (!ReportProgress(progress, 0.3, "reading the PTU")) return cancelled();
    auto ptu = LoadPtu(config.ptu, s.notes);
    if (!ptu) return std::unexpected(ptu.error());
    s.ptu = std::move(*ptu);
  }
  if (config.sonic.present()) {
    auto sonic = LoadSonic(config.sonic);
    if (!sonic) return std::unexpected(sonic.error());
    s.sonic = std::move(*sonic);
  }
  if (!ReportProgress(progress, 0.4, "reading the probe DAQ")) return cancelled();
  auto probe = probe_job.get();
  if (!probe) return std::unexpected(probe.error());
  s.probe = std::move(*probe);
  ReportProgress(progress, 1.0, "read");
  return s;
}

}  // namespace probecal::flight
