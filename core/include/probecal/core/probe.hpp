// What a multi-hole probe is: which hole sits where, the tip geometry, and its identity.
// Hole numbers are those of the instrument (1-based, as the calibration file or DAQ numbers them);
// the PortMap says which physical role each number plays so the coefficient code never depends on
// a vendor's numbering.
#pragma once

#include <optional>
#include <string>

#include "probecal/core/error.hpp"

namespace probecal {

// Physical role of a hole in probe body axes (x forward, y starboard, z down).
struct PortMap {
  int centre = 1;
  int right = 2;  // starboard: sees more pressure when beta > 0
  int left = 3;
  int down = 4;  // lower: sees more pressure when alpha > 0
  int up = 5;
  std::optional<int> body_static;  // static ring/port on the probe body, if any

  // Aeroprobe "AP Standard" numbering as observed in the NASA 16328 files: P2 is high at roll 0
  // and P4 at roll +90 deg, i.e. P2 right, P3 left, P4 down, P5 up; P6 the body static port.
  // The physical handedness against a given rig is not documented by the vendor (REFERENCE 10.4),
  // so a rig that mounts the probe otherwise supplies its own map.
  static PortMap AeroprobeStandard();
};

enum class TipShape { kUnknown, kHemispherical, kConical, kFaceted };

struct TipGeometry {
  TipShape shape = TipShape::kUnknown;
  std::optional<double> diameter_m;           // used for the Reynolds number
  std::optional<double> cone_half_angle_deg;  // conical/faceted tips
  std::optional<double> hole_angle_deg;       // side-hole normal against the axis
};

struct ProbeDescription {
  std::string serial;
  std::string model;
  int hole_count = 5;
  PortMap ports;
  std::string port_numbering = "AP Standard";
  TipGeometry tip;
  std::string notes;

  // Five holes, distinct port numbers in 1..hole_count (+ an optional body static), sane geometry.
  [[nodiscard]] Status Validate() const;
};

std::string_view ToString(TipShape shape);
Result<TipShape> ParseTipShape(std::string_view text);

}  // namespace probecal
