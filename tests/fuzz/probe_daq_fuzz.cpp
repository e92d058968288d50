// Fuzz target: the probe DAQ CSV reader, in Pa and (with a transducer map) in volts; a file that
// reads is written again.
#include <cstdint>
#include <string_view>

#include "probecal/core/instruments/probe_daq.hpp"

using namespace probecal::instruments;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  TransducerMap map;
  for (auto& hole : map.holes) hole = {1000.0, 0.5};
  auto file = ReadProbeDaqFile(text, ProbeDaqReadOptions{map});
  if (file)
    (void)WriteProbeDaqCsv(file->series,
                           ProbeDaqWriteOptions{file->device, file->serial, file->sample_rate_hz});
  (void)ReadProbeDaqCsv(text);
  return 0;
}
