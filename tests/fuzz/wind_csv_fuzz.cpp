// libFuzzer target: ReadWindCsv on arbitrary bytes must return a series or an Error, never crash
// or read out of bounds; whatever it accepts must survive WriteWindCsv -> ReadWindCsv with the
// same number of rows and the same flags.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "probecal/core/output/wind_csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  probecal::flight::WindProvenance provenance;
  const auto series = probecal::output::ReadWindCsv(text, &provenance);
  if (!series) return 0;
  const auto again =
      probecal::output::ReadWindCsv(probecal::output::WriteWindCsv(*series, provenance));
  if (!again || again->size() != series->size() || again->flags != series->flags) std::abort();
  return 0;
}
