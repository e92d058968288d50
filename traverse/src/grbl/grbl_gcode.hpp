// The host's lines as the simulated Grbl reads them (private to traverse/src/grbl): Grbl's
// pre-parser (spaces and control characters dropped, comments removed, letters upper-cased) and
// the subset of G-code blocks the simulator executes. Failures are Grbl error codes (error:N).
#pragma once

#include <array>
#include <expected>
#include <optional>
#include <string>
#include <string_view>

#include "probecal/traverse/grbl_codec.hpp"

namespace probecal::traverse::grbl {

// Grbl's pre-parser for one received line (without its terminator).
std::string CleanLine(std::string_view raw);

struct GcodeBlock {
  std::optional<int> motion;                           // G0 / G1
  std::optional<bool> incremental;                     // G91 true, G90 false
  std::optional<bool> inches;                          // G20 true, G21 false
  bool machine_coordinates = false;                    // G53
  std::optional<double> feed;                          // F (units/min)
  std::array<std::optional<double>, kAxisCount> axes;  // X Y Z
  [[nodiscard]] bool HasAxisWords() const {
    for (const auto& a : axes) {
      if (a) return true;
    }
    return false;
  }
};

// A cleaned G-code block (or the text after "$J=" when `jog`). Jogs accept only G20/G21,
// G90/G91, G53, axis words, F and N (error:16 otherwise), need F (error:22) and an axis (26).
std::expected<GcodeBlock, int> ParseGcodeBlock(std::string_view line, bool jog);

}  // namespace probecal::traverse::grbl
