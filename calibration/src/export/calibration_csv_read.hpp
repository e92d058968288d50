// Private to the export area: the report sections of the calibration CSV (speed reports,
// validation statistics and bins, warnings, sources), read by calibration_csv_read_reports.cpp.
#pragma once

#include <optional>
#include <string>

#include "csv_table.hpp"
#include "probecal/calibration/calibration_file.hpp"

namespace probecal::calibration::csv_read {

struct ReportTables {
  csv::Table speed_reports, validation, bins, warnings, sources;
  std::optional<csv::Table> methods, flagged;  // absent in files written before issue 21
};

// The five sections and the two optional ones, in file order.
Status ReadReportSections(csv::Reader& reader, ReportTables& tables);

// Fills speed_reports, validation, warnings and provenance.sources of `document`;
// `n_reports` and `has_validation` are the metadata rows "speed_reports" and "validation".
Status AssembleReports(const std::string& source, const csv::Row& n_reports,
                       const csv::Row& has_validation, ReportTables& tables,
                       CalibrationDocument& document);

}  // namespace probecal::calibration::csv_read
