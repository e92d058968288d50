// The simulated Grbl's pre-parser and G-code block parser (subset: G0 G1 G17 G20 G21 G53 G54 G90
// G91 G94, F, N, X Y Z).
#include "grbl_gcode.hpp"

#include <cmath>

namespace probecal::traverse::grbl {

std::string CleanLine(std::string_view raw) {
  std::string out;
  bool in_paren = false;
  for (char c : raw) {
    if (in_paren) {
      if (c == ')') in_paren = false;
      continue;
    }
    if (c == '(') {
      in_paren = true;
    } else if (c == ';') {
      break;
    } else if (static_cast<unsigned char>(c) <= ' ' || static_cast<unsigned char>(c) >= 0x7F) {
      continue;
    } else if (c >= 'a' && c <= 'z') {
      out += static_cast<char>(c - 'a' + 'A');
    } else {
      out += c;
    }
  }
  return out;
}

std::expected<GcodeBlock, int> ParseGcodeBlock(std::string_view line, bool jog) {
  GcodeBlock block;
  bool seen_motion = false, seen_distance = false, seen_units = false;
  unsigned seen_words = 0;  // bit per letter
  std::size_t pos = 0;
  while (pos < line.size()) {
    const char letter = line[pos++];
    if (letter < 'A' || letter > 'Z') return std::unexpected(1);
    const auto value = ReadGrblFloat(line, pos);
    if (!value) return std::unexpected(2);
    const bool integer = std::floor(*value) == *value;
    if (letter == 'G') {
      if (!integer) return std::unexpected(20);
      const int g = static_cast<int>(*value);
      if (g == 0 || g == 1) {
        if (jog) return std::unexpected(16);
        if (seen_motion) return std::unexpected(21);
        seen_motion = true;
        block.motion = g;
      } else if (g == 90 || g == 91) {
        if (seen_distance) return std::unexpected(21);
        seen_distance = true;
        block.incremental = g == 91;
      } else if (g == 20 || g == 21) {
        if (seen_units) return std::unexpected(21);
        seen_units = true;
        block.inches = g == 20;
      } else if (g == 53) {
        block.machine_coordinates = true;
      } else if (g == 17 || g == 54 || g == 94) {
        if (jog) return std::unexpected(16);
      } else {
        return std::unexpected(jog ? 16 : 20);
      }
      continue;
    }
    const unsigned bit = 1U << (letter - 'A');
    if (letter != 'M' && (seen_words & bit)) return std::unexpected(25);
    seen_words |= bit;
    switch (letter) {
      case 'F':
        if (*value < 0.0) return std::unexpected(4);
        block.feed = *value;
        break;
      case 'N':
        if (!integer || *value < 1.0 || *value > 9999999.0) return std::unexpected(27);
        break;
      case 'X':
      case 'Y':
      case 'Z':
        block.axes[static_cast<std::size_t>(letter - 'X')] = *value;
        break;
      default:
        return std::unexpected(jog ? 16 : 20);
    }
  }
  if (jog) {
    if (!block.feed) return std::unexpected(22);
    if (!block.HasAxisWords()) return std::unexpected(26);
  }
  if (block.machine_coordinates && block.motion && !block.HasAxisWords()) {
    return std::unexpected(26);
  }
  return block;
}

}  // namespace probecal::traverse::grbl
