// Step-response files: a delimited table (',', ';' or tab) with one header line, a time column
// (time[s] or t[s]; ms accepted) and one or more pressure columns with units (P1[Pa], p[kPa],
// dp [inH2O], ...). Blank lines and lines starting with '#' are skipped. Time zero is the instant
// the input step was applied (pre-trigger samples have t < 0). The parser is pure (bytes in,
// record out) and every error names file:line. Format: docs/frequency-response.md.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "probecal/core/error.hpp"
#include "probecal/core/step_response_fit.hpp"

namespace probecal {

// `column` picks a pressure column by its header ("P3[Pa]") or its name ("P3"), case-insensitive;
// empty means the only pressure column (several are an error that lists them). Values come back
// in Pa; time in s, strictly increasing; every value finite.
Result<StepRecord> ParseStepResponseCsv(std::string_view bytes, std::string_view source,
                                        std::string_view column = {});

Result<StepRecord> ReadStepResponseFile(const std::filesystem::path& path,
                                        std::string_view column = {});

// The record as a CSV the parser reads back: "time[s],<column>" with time shifted so that the
// input step is at t = 0 (rounded to 1 ns) and values with 4 decimals. Each line of `comment`
// becomes a leading "# " line.
std::string FormatStepResponseCsv(const StepRecord& record, std::string_view comment = {});

}  // namespace probecal
