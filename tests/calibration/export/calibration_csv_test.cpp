// Calibration CSV: JSON -> CSV -> import applies bit-for-bit like the original (polynomial and
// local, one and two speeds) and loses nothing the JSON file holds; malformed files give errors
// that name the file and the line.
#include "probecal/calibration/calibration_csv.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "export_test_support.hpp"
#include "probecal/core/delimited_text.hpp"
#include "probecal/core/file_io.hpp"

namespace probecal::calibration {
namespace {

using export_test::Case;

class CsvRoundTrip : public ::testing::TestWithParam<Case> {};

TEST_P(CsvRoundTrip, ImportAppliesBitForBitAndLosesNothing) {
  const Case& c = GetParam();
  const CalibrationDocument doc = export_test::FitDocument(c.files, c.method);
  const std::string csv = WriteCalibrationCsv(doc);
  auto back = ParseCalibrationCsv(csv, "cal.csv");
  ASSERT_TRUE(back) << back.error().ToString();
  ASSERT_EQ(back->calibration.speeds.size(), c.files.size());
  EXPECT_EQ(back->calibration.speeds[0].methods, doc.calibration.speeds[0].methods);
  if (c.method == SurfaceMethod::kAuto) {
    EXPECT_EQ(doc.calibration.speeds[0].MethodLabel(), "mixed") << "the case must stay mixed";
  }
  // The JSON file reads back to the same document too (a mixed speed: "methods").
  auto json = ParseCalibrationJson(WriteCalibrationJson(doc), "cal.json");
  ASSERT_TRUE(json) << json.error().ToString();
  EXPECT_EQ(WriteCalibrationJson(*json), WriteCalibrationJson(doc));
  for (const auto& points : export_test::ValidationSets(c)) {
    export_test::ExpectSameApply(doc.calibration, back->calibration, points);
  }
  // Everything the JSON file holds survives, and a second export is the same text.
  EXPECT_EQ(WriteCalibrationJson(*back), WriteCalibrationJson(doc));
  EXPECT_EQ(WriteCalibrationCsv(*back), csv);
}

INSTANTIATE_TEST_SUITE_P(Methods, CsvRoundTrip, ::testing::ValuesIn(export_test::Cases()),
                         [](const auto& p) { return std::string(p.param.name); });

class CsvErrors : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    doc_ = new CalibrationDocument(
        export_test::FitDocument({"16328-9/16328-9_M100.csv"}, SurfaceMethod::kPolynomial));
    text_ = new std::string(WriteCalibrationCsv(*doc_));
  }
  static void TearDownTestSuite() {
    delete doc_;
    delete text_;
  }
  // Line number (1-based) of the first line starting with `prefix`.
  static std::int64_t LineOf(std::string_view prefix) {
    for (const auto& l : text::SplitLines(*text_)) {
      if (l.text.starts_with(prefix)) return l.number;
    }
    ADD_FAILURE() << "no line starts with " << prefix;
    return 0;
  }
  static std::string ReplaceLine(std::int64_t number, std::string_view replacement) {
    std::string out;
    for (const auto& l : text::SplitLines(*text_)) {
      out += l.number == number ? replacement : l.text;
      out += '\n';
    }
    return out;
  }
  static Error ParseError(const std::string& bytes) {
    auto r = ParseCalibrationCsv(bytes, "bad.csv");
    EXPECT_FALSE(r);
    return r ? Error{} : r.error();
  }
  static inline CalibrationDocument* doc_ = nullptr;
  static inline std::string* text_ = nullptr;
};

// Issue 21: the method field and the outlier pass's sections.
TEST_F(CsvErrors, MethodsAndFlaggedPointsAreChecked) {
  const std::int64_t speed = LineOf("1,poly,");
  ASSERT_GT(speed, 0);
  std::string row;
  for (const auto& l : text::SplitLines(*text_)) {
    if (l.number == speed) row = std::string(l.text);
  }
  for (const char* bad : {"local/poly", "auto", "local/poly/auto/poly"}) {
    std::string replaced = row;
    replaced.replace(2, 4, bad);
    const Error e = ParseError(ReplaceLine(speed, replaced));
    EXPECT_EQ(e.line, speed) << bad;
    EXPECT_NE(e.ToString().find("method"), std::string::npos) << e.ToString();
  }
  const std::int64_t methods = LineOf("1,alpha_deg,poly,");
  ASSERT_GT(methods, 0);
  const Error e = ParseError(ReplaceLine(methods, "1,alpha_deg,auto,0.1,0.1"));
  EXPECT_EQ(e.line, methods);
  const std::int64_t header = LineOf("report,set,line");
  ASSERT_GT(header, 0);
  const Error f = ParseError(ReplaceLine(header + 1, "1,refit,3,0,0,alpha_deg,1,20,why"));
  EXPECT_EQ(f.line, header + 1);
  EXPECT_NE(f.ToString().find("fit or validation"), std::string::npos) << f.ToString();
}

TEST_F(CsvErrors, TheExportReadsBack) {
  auto r = ParseCalibrationCsv(*text_, "cal.csv");
  ASSERT_TRUE(r) << r.error().ToString();
  EXPECT_EQ(r->calibration.probe.serial, "16328-9");
  EXPECT_TRUE(text_->starts_with("probecal.calibration.csv,1\n"));
  // Saved with CRLF line ends (a Windows editor) it still reads, and applies the same.
  std::string crlf;
  for (char ch : *text_) crlf += ch == '\n' ? std::string("\r\n") : std::string(1, ch);
  auto windows = ParseCalibrationCsv(crlf, "crlf.csv");
  ASSERT_TRUE(windows) << windows.error().ToString();
  export_test::ExpectSameApply(doc_->calibration, windows->calibration,
                               export_test::LoadSpeed("16328-9/16328-9_M100.csv").validation);
}

TEST_F(CsvErrors, WrongFormatLine) {
  Error e = ParseError(ReplaceLine(1, "probecal.calibration.json,1"));
  EXPECT_EQ(e.file, "bad.csv");
  EXPECT_EQ(e.line, 1);
  EXPECT_NE(e.message.find("not a probecal calibration CSV"), std::string::npos) << e.message;
  e = ParseError(ReplaceLine(1, "probecal.calibration.csv,2"));
  EXPECT_EQ(e.line, 1);
  EXPECT_NE(e.message.find("version '2' is not supported"), std::string::npos) << e.message;
  EXPECT_EQ(ParseError("").line, 1);
}

TEST_F(CsvErrors, BadNumberNamesLineAndColumn) {
  const std::int64_t line = LineOf("1,beta_deg,4,");  // a coefficient row
  std::string row = "1,beta_deg,4,1,1,0.12.5";
  const Error e = ParseError(ReplaceLine(line, row));
  EXPECT_EQ(e.file, "bad.csv");
  EXPECT_EQ(e.line, line);
  EXPECT_NE(e.message.find("column coefficient: '0.12.5' is not a number"), std::string::npos)
      << e.message;
  EXPECT_NE(e.ToString().find("bad.csv:" + std::to_string(line) + ":"), std::string::npos);
}

TEST_F(CsvErrors, WrongExponentsAreRejected) {
  const std::int64_t line = LineOf("1,alpha_deg,4,");
  const Error e = ParseError(ReplaceLine(line, "1,alpha_deg,4,2,0,0.5"));
  EXPECT_EQ(e.line, line);
  EXPECT_NE(e.message.find("column i"), std::string::npos) << e.message;
}

TEST_F(CsvErrors, TruncatedFilesAreRejectedWithTheirLine) {
  const auto lines = text::SplitLines(*text_);
  // Cut inside a coefficient row, after a whole coefficient row, and before [end].
  const std::int64_t coef = LineOf("1,cp_total,7,");
  const std::size_t mid = static_cast<std::size_t>(lines[coef - 1].offset) + 8;
  Error e = ParseError(text_->substr(0, mid));
  EXPECT_EQ(e.file, "bad.csv");
  EXPECT_EQ(e.line, coef);
  e = ParseError(text_->substr(0, static_cast<std::size_t>(lines[coef].offset)));
  EXPECT_EQ(e.line, coef);
  EXPECT_NE(e.message.find("truncated"), std::string::npos) << e.message;
  e = ParseError(text_->substr(0, text_->rfind("[end]")));
  EXPECT_GT(e.line, coef);
  EXPECT_NE(e.message.find("[end]"), std::string::npos) << e.message;
  // A cut inside a quoted field names the line where the field starts.
  const std::size_t quote = text_->find("\"probecal fit");
  e = ParseError(text_->substr(0, quote + 5));
  EXPECT_NE(e.message.find("unterminated quoted field"), std::string::npos) << e.message;
  EXPECT_EQ(e.line, LineOf("provenance.command,"));
}

TEST_F(CsvErrors, StructureErrors) {
  Error e = ParseError(ReplaceLine(LineOf("speed,output,term,"), "speed,output,term,i,j,value"));
  EXPECT_EQ(e.line, LineOf("speed,output,term,"));
  EXPECT_NE(e.message.find("header must read"), std::string::npos) << e.message;
  e = ParseError(ReplaceLine(LineOf("probe.holes,"), "probe.wholes,5"));
  EXPECT_EQ(e.line, LineOf("probe.holes,"));
  EXPECT_NE(e.message.find("unknown key"), std::string::npos) << e.message;
  e = ParseError(ReplaceLine(LineOf("[local]"), "[locale]"));
  EXPECT_EQ(e.line, LineOf("[local]"));
  e = ParseError(*text_ + "1,2,3\n");
  EXPECT_NE(e.message.find("after [end]"), std::string::npos) << e.message;
}

TEST_F(CsvErrors, FilesAreWrittenAtomicallyAndMissingOnesNamed) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / "probecal_csv_files";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  ASSERT_TRUE(WriteCalibrationCsvFile(*doc_, dir / "cal.csv"));
  auto r = ReadCalibrationCsvFile(dir / "cal.csv");
  ASSERT_TRUE(r) << r.error().ToString();
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1);
  auto missing = ReadCalibrationCsvFile(dir / "none.csv");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().file, (dir / "none.csv").string());
  EXPECT_FALSE(WriteCalibrationCsvFile(*doc_, dir / "no-such-dir" / "cal.csv"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace probecal::calibration
