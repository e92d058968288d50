// Sectioned CSV: writer, RFC 4180 record splitter, and the section reader (csv_table.hpp).
#include "csv_table.hpp"

#include <charconv>

#include "probecal/core/delimited_text.hpp"

namespace probecal::calibration::csv {
namespace {

bool NeedsQuotes(std::string_view f, bool first) {
  if (f.empty()) return false;
  if (f.find_first_of(",\"\r\n") != std::string_view::npos) return true;
  if (f.front() == ' ' || f.front() == '\t' || f.back() == ' ' || f.back() == '\t') return true;
  return first && (f.front() == '[' || f.front() == '#');
}

void AppendField(std::string& out, std::string_view f, bool first) {
  if (!NeedsQuotes(f, first)) {
    out += f;
    return;
  }
  out += '"';
  for (char c : f) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
}

std::string Quoted(std::string_view s) { return "'" + std::string(s) + "'"; }

}  // namespace

void Writer::Line(std::string_view raw) {
  out_ += raw;
  out_ += '\n';
}

void Writer::Section(std::string_view name, Columns columns) {
  out_ += '\n';
  out_ += '[';
  out_ += name;
  out_ += "]\n";
  std::vector<std::string> header(columns.begin(), columns.end());
  Row(header);
}

void Writer::Row(std::initializer_list<std::string> fields) {
  Row(std::vector<std::string>(fields));
}

void Writer::Row(const std::vector<std::string>& fields) {
  for (std::size_t k = 0; k < fields.size(); ++k) {
    if (k > 0) out_ += ',';
    AppendField(out_, fields[k], k == 0);
  }
  out_ += '\n';
}

Result<std::vector<Record>> SplitRecords(std::string_view bytes, const std::string& source) {
  std::vector<Record> records;
  std::int64_t line = 1;
  std::size_t i = 0;
  const std::size_t n = bytes.size();
  while (i < n) {
    Record r;
    r.line = line;
    std::string field;
    bool quoted = false;
    bool end_of_record = false;
    while (!end_of_record) {
      if (i < n && bytes[i] == '"' && field.empty()) {
        // Quoted field: runs to the closing quote, line breaks included.
        quoted = true;
        const std::int64_t start_line = line;
        ++i;
        for (;;) {
          if (i >= n) return MakeParseError(source, start_line, "unterminated quoted field");
          const char c = bytes[i++];
          if (c == '"') {
            if (i < n && bytes[i] == '"') {
              field += '"';
              ++i;
              continue;
            }
            break;
          }
          if (c == '\n') ++line;
          field += c;
        }
        if (i < n && bytes[i] != ',' && bytes[i] != '\n' && bytes[i] != '\r') {
          return MakeParseError(source, line, "characters after a closing quote");
        }
      }
      while (i < n && bytes[i] != ',' && bytes[i] != '\n' && bytes[i] != '\r') {
        if (bytes[i] == '"') return MakeParseError(source, line, "quote inside an unquoted field");
        field += bytes[i++];
      }
      if (r.fields.empty()) r.first_quoted = quoted;
      r.fields.push_back(std::move(field));
      field.clear();
      quoted = false;
      if (i < n && bytes[i] == ',') {
        ++i;
        continue;
      }
      // End of line (LF, CRLF or CR) or of the bytes.
      if (i < n && bytes[i] == '\r') ++i;
      if (i < n && bytes[i] == '\n') ++i;
      ++line;
      end_of_record = true;
    }
    const bool blank = r.fields.size() == 1 && r.fields[0].empty() && !r.first_quoted;
    const bool comment = !r.first_quoted && !r.fields[0].empty() && r.fields[0].front() == '#';
    if (!blank && !comment) records.push_back(std::move(r));
  }
  return records;
}

const std::string& Row::Text(std::size_t column) const { return record_->fields[column]; }

std::unexpected<Error> Row::Fail(const std::string& what) const {
  return MakeParseError(*source_, record_->line, "[" + std::string(section_) + "] " + what);
}

std::unexpected<Error> Row::FailColumn(std::size_t column, const std::string& what) const {
  return Fail("column " + std::string(columns_[column]) + ": " + what);
}

Result<double> Row::Number(std::size_t column) const {
  const auto v = text::ParseDouble(Text(column));
  if (!v) return FailColumn(column, Quoted(Text(column)) + " is not a number");
  return *v;
}

Result<std::optional<double>> Row::OptionalNumber(std::size_t column) const {
  if (Text(column).empty()) return std::optional<double>{};
  auto v = Number(column);
  if (!v) return std::unexpected(v.error());
  return std::optional<double>(*v);
}

Result<std::int64_t> Row::Integer(std::size_t column, std::int64_t lo, std::int64_t hi) const {
  const std::string& t = Text(column);
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || ec != std::errc{} || end != t.data() + t.size()) {
    return FailColumn(column, Quoted(t) + " is not an integer");
  }
  if (v < lo || v > hi) {
    return FailColumn(
        column, std::to_string(v) + " outside " + std::to_string(lo) + ".." + std::to_string(hi));
  }
  return v;
}

Status Row::Expect(std::size_t column, std::string_view expected) const {
  if (Text(column) != expected) {
    return FailColumn(column, "expected " + Quoted(expected) + ", found " + Quoted(Text(column)));
  }
  return {};
}

bool Reader::IsSectionLine(const Record& r) const {
  return r.fields.size() == 1 && !r.first_quoted && r.fields[0].size() >= 2 &&
         r.fields[0].front() == '[' && r.fields[0].back() == ']';
}

std::unexpected<Error> Reader::FailAtEnd(const std::string& what) const {
  const std::int64_t line = records_.empty() ? 1 : records_.back().line;
  return MakeParseError(source_, line, "file ends after this line: " + what + " (truncated?)");
}

Result<const Row*> Table::Take(const std::string& source, const std::string& what) {
  if (next >= rows.size()) {
    return MakeParseError(source, line, "[" + std::string(name) + "] has no row for " + what);
  }
  return &rows[next++];
}

Status Table::Done() const {
  if (next < rows.size()) {
    return rows[next].Fail("row out of place: no speed, report or scope expects it here");
  }
  return {};
}

Result<Table> Reader::Section(std::string_view name, Columns columns) {
  const std::string title = "[" + std::string(name) + "]";
  if (next_ >= records_.size()) return FailAtEnd("missing section " + title);
  const Record& head = records_[next_];
  if (!IsSectionLine(head) || head.fields[0] != title) {
    return MakeParseError(source_, head.line, "expected section " + title);
  }
  ++next_;
  if (next_ >= records_.size()) return FailAtEnd("missing the header row of " + title);
  const Record& header = records_[next_];
  if (!std::equal(header.fields.begin(), header.fields.end(), columns.begin(), columns.end())) {
    std::string want;
    for (auto c : columns) want += (want.empty() ? "" : ",") + std::string(c);
    return MakeParseError(source_, header.line, title + " header must read '" + want + "'");
  }
  ++next_;
  Table table{name, head.line, {}, 0};
  std::vector<Row>& rows = table.rows;
  while (next_ < records_.size() && !IsSectionLine(records_[next_])) {
    const Record& r = records_[next_++];
    if (r.fields.size() != columns.size()) {
      return MakeParseError(source_, r.line,
                            title + " row has " + std::to_string(r.fields.size()) +
                                " fields, expected " + std::to_string(columns.size()));
    }
    rows.emplace_back(&r, &source_, columns, name);
  }
  return table;
}

Status Reader::End() {
  if (next_ >= records_.size()) return FailAtEnd("missing section [end]");
  const Record& r = records_[next_];
  if (!IsSectionLine(r) || r.fields[0] != "[end]") {
    return MakeParseError(source_, r.line, "expected section [end]");
  }
  if (next_ + 1 < records_.size()) {
    return MakeParseError(source_, records_[next_ + 1].line, "data after [end]");
  }
  return {};
}

}  // namespace probecal::calibration::csv
