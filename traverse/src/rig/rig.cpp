#include "probecal/traverse/rig.hpp"

#include <cmath>

#include "probecal/traverse/dsa3217_scanner.hpp"
#include "probecal/traverse/grbl_controller.hpp"
#include "probecal/traverse/streamer_scanner.hpp"
#include "probecal/traverse/transport.hpp"
#include "probecal/traverse/vxm_controller.hpp"

namespace probecal::traverse {
void AppendSamples(RigSamples& to, const RigSamples& from) {
  for (int h = 0; h < 5; ++h) {
    to.hole_pa[h].insert(to.hole_pa[h].end(), from.hole_pa[h].begin(), from.hole_pa[h].end());
  }
  auto cat = [](auto& a, const auto& b) { a.insert(a.end(), b.begin(), b.end()); };
  cat(to.total_pa, from.total_pa);
  cat(to.static_pa, from.static_pa);
  cat(to.dynamic_pa, from.dynamic_pa);
  cat(to.device_time_s, from.device_time_s);
  cat(to.frame_index, from.frame_index);
  to.flags |= from.flags;
  to.missing_frames += from.missing_frames;
}

Result<Rig> OpenRig(const RigConfig& config, std::shared_ptr<Clock> clock) {
  if (auto ok = config.Validate(); !ok) return std::unexpected(ok.error());
  Rig rig;
  rig.name = config.name;
  rig.ambient = config.ambient;
  rig.channels = config.scanner.channels;
  rig.scan.channels = rig.channels.ScanChannels();
  rig.scan.rate_hz = config.scanner.rate_hz;
  rig.scan.block_frames = config.scanner.block_frames;
  rig.scan.averaging = config.scanner.averaging;
  if (auto ok = rig.scan.Validate(); !ok) return std::unexpected(ok.error());

  auto transport = OpenTransport(config.traverse.port, config.traverse.serial);
  if (!transport) return std::unexpected(transport.error());
  const Milliseconds reply{config.traverse.reply_timeout_ms};
  std::unique_ptr<MotionController> controller;
  if (config.traverse.controller == ControllerKind::kVxm) {
    VxmControllerOptions o;
    o.reply_timeout = reply;
    controller = std::make_unique<VxmController>(std::move(*transport), clock, o);
  } else {
    GrblControllerOptions o;
    o.reply_timeout = reply;
    // Grbl does not answer '?' while homing: QueryStatus waits a little for $H's ok. In virtual
    // time a short wait is enough (a missing ok only means "still homing").
    if (clock->IsVirtual()) o.homing_poll_wait = Milliseconds{2};
    controller = std::make_unique<GrblController>(std::move(*transport), clock, o);
  }
  rig.traverse =
      std::make_unique<PitchYawTraverse>(std::move(controller), config.traverse.axes, clock);
  const Milliseconds scan_reply{config.scanner.reply_timeout_ms};
  if (config.scanner.driver == ScannerKind::kDsa3217) {
    Dsa3217Options o;
    o.reply_timeout = scan_reply;
    // After STOP the module's frames in flight are drained until the line is quiet. In virtual
    // time the simulator is in this process and a few milliseconds of real time are plenty.
    if (clock->IsVirtual()) o.stop_drain = Milliseconds{10};
    rig.scanner = std::make_unique<Dsa3217Scanner>(config.scanner.port, clock, o);
  } else {
    StreamerOptions o;
    o.serial = config.scanner.serial;
    o.reply_timeout = scan_reply;
    rig.scanner = std::make_unique<StreamerScanner>(config.scanner.port, clock, o);
  }
  return rig;
}

Status ConnectRig(Rig& rig) {
  if (auto ok = rig.traverse->Connect(); !ok) return ok;
  if (auto ok = rig.scanner->Connect(); !ok) return ok;
  return rig.scanner->Configure(rig.scan);
}

Status StartSampling(Rig& rig) { return rig.scanner->Start(); }

Status StopSampling(Rig& rig) { return rig.scanner->Stop(); }

Result<RigSamples> ReadSamples(Rig& rig, double seconds, std::stop_token stop) {
  if (!(seconds > 0.0 && std::isfinite(seconds))) {
    return MakeError(ErrorCode::kInvalidArgument, "sample: duration must be > 0 s");
  }
  const double block_s = static_cast<double>(rig.scan.block_frames) / rig.scan.rate_hz;
  const auto blocks = static_cast<std::size_t>(std::max(1.0, std::ceil(seconds / block_s - 1e-9)));
  // A block may take its own duration plus a generous allowance of real time.
  const auto timeout =
      std::chrono::milliseconds(static_cast<std::int64_t>(1000.0 * block_s) + 2000);
  RigSamples all;
  for (std::size_t b = 0; b < blocks; ++b) {
    if (stop.stop_requested()) {
      (void)rig.scanner->Stop();
      return MakeError(ErrorCode::kCancelled, "sampling cancelled");
    }
    auto block = rig.scanner->ReadBlock(timeout);
    if (!block) {
      (void)rig.scanner->Stop();
      return std::unexpected(block.error());
    }
    auto converted = rig.channels.Convert(*block);
    if (!converted) {
      (void)rig.scanner->Stop();
      return std::unexpected(converted.error());
    }
    AppendSamples(all, *converted);
  }
  return all;
}

Result<RigSamples> SampleRig(Rig& rig, double seconds, std::stop_token stop) {
  if (auto ok = StartSampling(rig); !ok) return std::unexpected(ok.error());
  auto samples = ReadSamples(rig, seconds, stop);
  if (!samples) return samples;
  if (auto ok = StopSampling(rig); !ok) return std::unexpected(ok.error());
  return samples;
}

}  // namespace probecal::traverse
