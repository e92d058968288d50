// The rig configuration (JSON, schema "probecal.rig" version 1, docs/rig.md): the traverse
// (controller, port, axes, kinematics), the scanner (driver, port, rate, channel map and sensor
// conversions) and the ambient conditions the operator enters. Read with every field checked;
// errors name the file and the JSON path ("rig.json: traverse.axes.pitch.steps_per_degree: ...").
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "probecal/core/error.hpp"
#include "probecal/traverse/channel_map.hpp"
#include "probecal/traverse/pitch_yaw_traverse.hpp"
#include "probecal/traverse/transport.hpp"

namespace probecal::traverse {

enum class ControllerKind { kVxm, kGrbl };
enum class ScannerKind { kDsa3217, kSerialStreamer };
std::string_view ToString(ControllerKind kind);  // "vxm" | "grbl"
std::string_view ToString(ScannerKind kind);     // "dsa3217" | "streamer"

struct TraverseSection {
  ControllerKind controller = ControllerKind::kVxm;
  std::string port;  // transport.hpp port string
  SerialSettings serial;
  int reply_timeout_ms = 500;
  TraverseConfig axes;
};

struct ScannerSection {
  ScannerKind driver = ScannerKind::kDsa3217;
  std::string port;
  SerialSettings serial;  // for the serial streamer
  double rate_hz = 100.0;
  std::size_t block_frames = 50;
  int averaging = 1;
  int reply_timeout_ms = 1000;
  ChannelMap channels;
};

struct AmbientSection {
  double pressure_pa = 101325.0;  // barometric, absolute
  double temperature_k = 293.15;
  double relative_humidity_pct = 40.0;
};

struct RigConfig {
  std::string name;
  TraverseSection traverse;
  ScannerSection scanner;
  AmbientSection ambient;

  [[nodiscard]] Status Validate() const;
};

Result<RigConfig> ParseRigConfig(std::string_view bytes, std::string_view source);
Result<RigConfig> ReadRigConfig(const std::filesystem::path& path);
std::string WriteRigConfig(const RigConfig& config);

}  // namespace probecal::traverse
