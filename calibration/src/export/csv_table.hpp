// Private to the export area: a sectioned CSV file (RFC 4180 fields) as the calibration CSV uses
// it. A section is a line "[name]", a header row naming its columns, then data rows; blank lines
// and lines starting with '#' are skipped. Fields that hold a delimiter, a quote, a line break,
// leading/trailing spaces, or (in the first column) a leading '[' or '#' are double-quoted, with
// "" for a quote, so any string survives. The reader checks every section name, header and field
// count, and its errors name the file and the line.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "probecal/core/error.hpp"

namespace probecal::calibration::csv {

using Columns = std::span<const std::string_view>;

class Writer {
 public:
  void Line(std::string_view raw);  // written as is (the format line, comments)
  void Section(std::string_view name, Columns columns);
  void Row(std::initializer_list<std::string> fields);
  void Row(const std::vector<std::string>& fields);
  [[nodiscard]] std::string Take() { return std::move(out_); }

 private:
  std::string out_;
};

struct Record {
  std::int64_t line = 0;  // where the record starts (1-based)
  std::vector<std::string> fields;
  bool first_quoted = false;
};

// Splits bytes into records (quoted fields may span lines); blank and '#' lines are dropped.
Result<std::vector<Record>> SplitRecords(std::string_view bytes, const std::string& source);

// One data row of a section, with typed field access; errors name file, line and column.
class Row {
 public:
  Row(const Record* record, const std::string* source, Columns columns, std::string_view section)
      : record_(record), source_(source), columns_(columns), section_(section) {}

  [[nodiscard]] std::int64_t line() const { return record_->line; }
  [[nodiscard]] const std::string& Text(std::size_t column) const;
  [[nodiscard]] Result<double> Number(std::size_t column) const;
  // Empty field = not given.
  [[nodiscard]] Result<std::optional<double>> OptionalNumber(std::size_t column) const;
  [[nodiscard]] Result<std::int64_t> Integer(std::size_t column, std::int64_t lo,
                                             std::int64_t hi) const;
  // The field must read `expected` (an index or a name that the layout fixes).
  [[nodiscard]] Status Expect(std::size_t column, std::string_view expected) const;
  [[nodiscard]] std::unexpected<Error> Fail(const std::string& what) const;
  [[nodiscard]] std::unexpected<Error> FailColumn(std::size_t column,
                                                  const std::string& what) const;

 private:
  const Record* record_;
  const std::string* source_;
  Columns columns_;
  std::string_view section_;
};

// The rows of one section, taken in order by the assembler; `line` is the section's own line.
struct Table {
  std::string_view name;
  std::int64_t line = 0;
  std::vector<Row> rows;
  std::size_t next = 0;

  [[nodiscard]] const Row* Peek() const { return next < rows.size() ? &rows[next] : nullptr; }
  // The next row, or an error (at the section line) saying that the row for `what` is missing.
  Result<const Row*> Take(const std::string& source, const std::string& what);
  // Every row was taken; else an error at the first one left over.
  [[nodiscard]] Status Done() const;
};

// Walks the records section by section, in the order the layout fixes.
class Reader {
 public:
  Reader(std::vector<Record> records, std::string source)
      : records_(std::move(records)), source_(std::move(source)) {}

  // The next record (nullptr at the end), and moving past it.
  [[nodiscard]] const Record* Peek() const {
    return next_ < records_.size() ? &records_[next_] : nullptr;
  }
  void Advance() { ++next_; }
  // "[name]", the header row `columns`, then the rows up to the next section.
  Result<Table> Section(std::string_view name, Columns columns);
  // "[end]" and nothing after it.
  Status End();
  [[nodiscard]] const std::string& source() const { return source_; }
  [[nodiscard]] std::unexpected<Error> FailAtEnd(const std::string& what) const;

 private:
  [[nodiscard]] bool IsSectionLine(const Record& r) const;

  std::vector<Record> records_;
  std::string source_;
  std::size_t next_ = 0;
};

}  // namespace probecal::calibration::csv
