// The probe DAQ CSV file (our format, docs/flight-files.md): the five hole pressures of the
// flight probe as the on-board DAQ records them, in Pa or in transducer volts.
//
//   # probecal.probe-daq v1
//   # device: ...            (optional `# key: value` lines: device, serial, sample_rate_hz,
//   # units: Pa               units = Pa | V; other keys are kept)
//   time_s,p1_pa,p2_pa,p3_pa,p4_pa,p5_pa[,p_ref_abs_pa]     or     time_s,p1_v,...,p5_v
//
// Holes: P1 centre, P2 right, P3 left, P4 down, P5 up (coefficients.hpp: Cp_yaw = (P2 - P3)/D,
// Cp_pitch = (P4 - P5)/D). A 20-minute flight at 1 kHz is 1.2 M rows, so the reader is a single
// allocation-free pass (std::from_chars).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "probecal/core/error.hpp"
#include "probecal/core/flight/streams.hpp"

namespace probecal::instruments {

// Volts to pascal per hole (P1..P5): p = (v - zero_offset_v) * pa_per_volt.
struct TransducerMap {
  struct Channel {
    double pa_per_volt = 0.0;
    double zero_offset_v = 0.0;
  };
  std::array<Channel, 5> holes{};
  [[nodiscard]] Status Validate() const;  // finite, pa_per_volt != 0
};

struct ProbeDaqReadOptions {
  std::optional<TransducerMap> transducers;  // required for a file in volts
  [[nodiscard]] Status Validate() const;
};

struct ProbeDaqFile {
  flight::ProbeDaqSeries series;  // Pa
  std::string units;              // "Pa" or "V": what the file held
  std::string device, serial;
  std::optional<double> sample_rate_hz;
  std::vector<std::pair<std::string, std::string>> metadata;  // every `# key: value` line
};

// Errors carry Error::line (and Error::offset of the line): no magic line, bad header (missing,
// duplicate, unknown or mixed-unit column), a non-numeric field (column number and name), time
// not strictly increasing, a file in volts without a transducer map. NaN pressures are kept
// (a missing sample); times must be finite.
Result<ProbeDaqFile> ReadProbeDaqFile(std::string_view bytes, const ProbeDaqReadOptions& = {});
Result<flight::ProbeDaqSeries> ReadProbeDaqCsv(std::string_view bytes,
                                               const ProbeDaqReadOptions& options = {});

struct ProbeDaqWriteOptions {
  std::string device;
  std::string serial;
  std::optional<double> sample_rate_hz;
  [[nodiscard]] Status Validate() const;  // one-line texts; rate finite and > 0
};

// Pa, time with 6 decimals (1 us), pressures with 3 decimals (1e-3 Pa); the p_ref_abs_pa column
// when reference_pa is set. Line breaks in the option texts are written as spaces.
std::string WriteProbeDaqCsv(const flight::ProbeDaqSeries& series,
                             const ProbeDaqWriteOptions& options);

}  // namespace probecal::instruments
