// MATLAB export: JSON -> .mat -> import applies bit-for-bit like the original (polynomial and
// local, one and two speeds); the file holds the documented fields, read here with matio alone,
// and a surface evaluated from those fields by the documented formula matches probecal's; bad
// files and paths give errors that name the path.
#include "probecal/calibration/calibration_mat.hpp"

#include <gtest/gtest.h>
#include <matio.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "export_test_support.hpp"

namespace probecal::calibration {
namespace {

namespace fs = std::filesystem;
using export_test::Case;

fs::path FreshDir(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("probecal_mat_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::size_t FileCount(const fs::path& dir) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), {}));
}

class MatRoundTrip : public ::testing::TestWithParam<Case> {};

TEST_P(MatRoundTrip, ImportAppliesBitForBitAndLosesNothing) {
  const Case& c = GetParam();
  const CalibrationDocument doc = export_test::FitDocument(c.files, c.method);
  const fs::path dir = FreshDir(c.name);
  const fs::path file = dir / "cal.mat";
  ASSERT_TRUE(WriteCalibrationMat(doc, file));
  EXPECT_EQ(FileCount(dir), 1U);  // no temporary left beside it
  auto back = ReadCalibrationMat(file);
  ASSERT_TRUE(back) << back.error().ToString();
  ASSERT_EQ(back->calibration.speeds.size(), c.files.size());
  for (const auto& points : export_test::ValidationSets(c)) {
    export_test::ExpectSameApply(doc.calibration, back->calibration, points);
  }
  EXPECT_EQ(WriteCalibrationJson(*back), WriteCalibrationJson(doc));
  // Overwriting an existing export works (rename over it).
  ASSERT_TRUE(WriteCalibrationMat(*back, file));
  EXPECT_EQ(FileCount(dir), 1U);
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Methods, MatRoundTrip, ::testing::ValuesIn(export_test::Cases()),
                         [](const auto& p) { return std::string(p.param.name); });

// Plain matio access, as a MATLAB user's script would see the fields.
matvar_t* F(matvar_t* s, const char* name, std::size_t index = 0) {
  matvar_t* f = Mat_VarGetStructFieldByName(s, name, index);
  EXPECT_NE(f, nullptr) << name;
  return f;
}
double Scalar(matvar_t* s, const char* name, std::size_t index = 0) {
  matvar_t* f = F(s, name, index);
  EXPECT_EQ(f->class_type, MAT_C_DOUBLE) << name;
  EXPECT_EQ(f->dims[0] * f->dims[1], 1U) << name;
  return *static_cast<const double*>(f->data);
}
std::string Chars(matvar_t* v) {
  EXPECT_EQ(v->class_type, MAT_C_CHAR);
  std::string s;
  const auto* u = static_cast<const std::uint16_t*>(v->data);
  for (std::size_t k = 0; k < v->dims[0] * v->dims[1]; ++k) s += static_cast<char>(u[k]);
  return s;
}
std::pair<std::size_t, std::size_t> Size(matvar_t* v) { return {v->dims[0], v->dims[1]}; }

// The documented formula: Legendre recurrence and the exponent matrix, nothing from probecal.
double EvaluateFromFields(matvar_t* surface, double cp_yaw, double cp_pitch) {
  const auto* centre = static_cast<const double*>(F(surface, "input_centre")->data);
  const auto* half = static_cast<const double*>(F(surface, "input_half_range")->data);
  const int order = static_cast<int>(Scalar(surface, "order"));
  matvar_t* e = F(surface, "exponents");
  const auto* exps = static_cast<const double*>(e->data);
  const auto* coef = static_cast<const double*>(F(surface, "coefficients")->data);
  const double s = (cp_yaw - centre[0]) / half[0], t = (cp_pitch - centre[1]) / half[1];
  std::vector<double> ps(order + 2, 1.0), pt(order + 2, 1.0);
  ps[1] = s;
  pt[1] = t;
  for (int n = 1; n < order; ++n) {
    ps[n + 1] = ((2 * n + 1) * s * ps[n] - n * ps[n - 1]) / (n + 1);
    pt[n + 1] = ((2 * n + 1) * t * pt[n] - n * pt[n - 1]) / (n + 1);
  }
  double sum = 0.0;
  const std::size_t terms = e->dims[0];
  for (std::size_t k = 0; k < terms; ++k) {
    sum += coef[k] * ps[static_cast<int>(exps[k])] * pt[static_cast<int>(exps[terms + k])];
  }
  return sum;
}

TEST(MatFields, HoldTheDocumentedFields) {
  const CalibrationDocument poly = export_test::FitDocument(
      {"16328-8/16328-8_M100.csv", "16328-8/16328-8_M200.csv"}, SurfaceMethod::kPolynomial);
  const fs::path dir = FreshDir("fields");
  ASSERT_TRUE(WriteCalibrationMat(poly, dir / "poly.mat"));
  mat_t* m = Mat_Open((dir / "poly.mat").c_str(), MAT_ACC_RDONLY);
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(Mat_GetVersion(m), MAT_FT_MAT5);
  matvar_t* top = Mat_VarRead(m, "probecal_calibration");
  ASSERT_NE(top, nullptr);
  const char* expected[] = {"schema",
                            "schema_version",
                            "outputs",
                            "probe",
                            "coefficients",
                            "angle_convention",
                            "min_denominator_fraction",
                            "cone_margin_deg",
                            "speed_variable",
                            "speed_values",
                            "speeds",
                            "validation",
                            "speed_reports",
                            "warnings",
                            "provenance",
                            "uncertainty"};
  ASSERT_EQ(Mat_VarGetNumberOfFields(top), std::size(expected));
  for (std::size_t k = 0; k < std::size(expected); ++k) {
    EXPECT_STREQ(Mat_VarGetStructFieldnames(top)[k], expected[k]);
  }
  EXPECT_EQ(Chars(F(top, "schema")), "probecal.calibration.mat");
  EXPECT_EQ(Scalar(top, "schema_version"), 1.0);
  EXPECT_EQ(Chars(F(top, "coefficients")), "treaster-yocum");
  EXPECT_EQ(Chars(F(F(top, "probe"), "serial")), "16328-8");
  EXPECT_EQ(Scalar(F(F(top, "probe"), "ports"), "down"), 4.0);
  EXPECT_EQ(Size(F(top, "outputs")), (std::pair<std::size_t, std::size_t>{1, 4}));
  EXPECT_EQ(Chars(Mat_VarGetCell(F(top, "outputs"), 2)), "cp_total");
  matvar_t* speeds = F(top, "speeds");
  EXPECT_EQ(Size(speeds), (std::pair<std::size_t, std::size_t>{1, 2}));
  matvar_t* values = F(top, "speed_values");
  EXPECT_EQ(static_cast<const double*>(values->data)[1],
            poly.calibration.speeds[1].conditions.mach);
  EXPECT_EQ(Chars(F(speeds, "method", 1)), "poly");
  EXPECT_EQ(Scalar(F(speeds, "conditions", 1), "dynamic_pressure_pa"),
            poly.calibration.speeds[1].conditions.dynamic_pressure_pa);
  for (std::size_t k = 0; k < 2; ++k) {
    for (int j = 0; j < kSurfaceOutputCount; ++j) {
      const PolynomialSurface& p = poly.calibration.speeds[k].surfaces[j];
      matvar_t* sv = F(F(speeds, "surfaces", k), std::string(OutputName(j)).c_str());
      const auto terms = static_cast<std::size_t>(TermCount(p.order));
      EXPECT_EQ(Scalar(sv, "order"), p.order);
      EXPECT_EQ(Size(F(sv, "exponents")), (std::pair<std::size_t, std::size_t>{terms, 2}));
      EXPECT_EQ(Size(F(sv, "coefficients")), (std::pair<std::size_t, std::size_t>{terms, 1}));
      EXPECT_EQ(static_cast<const double*>(F(sv, "coefficients")->data)[terms - 1],
                p.coefficients.back());
      for (auto [x, y] : {std::pair{0.0, 0.0}, std::pair{0.8, -1.1}, std::pair{-1.7, 0.4}}) {
        const double ours = p.Evaluate(x, y);
        EXPECT_NEAR(EvaluateFromFields(sv, x, y), ours, 1e-12 * (1.0 + std::abs(ours)));
      }
    }
    EXPECT_EQ(Size(F(speeds, "local", k)), (std::pair<std::size_t, std::size_t>{0, 0}));
    EXPECT_EQ(F(speeds, "cv_rmse", k)->dims[1], 4U);
  }
  matvar_t* validation = F(top, "validation");
  EXPECT_EQ(Scalar(F(validation, "alpha_deg"), "rmse"), poly.validation->alpha_deg.rmse);
  EXPECT_EQ(F(validation, "bins")->dims[1], poly.validation->bins.size());
  EXPECT_EQ(Size(F(top, "speed_reports")), (std::pair<std::size_t, std::size_t>{1, 2}));
  EXPECT_EQ(Chars(F(F(top, "provenance"), "command")), poly.provenance.command);
  EXPECT_EQ(Scalar(F(F(top, "provenance"), "sources"), "bytes", 1), 1234.0);
  Mat_VarFree(top);
  Mat_Close(m);

  const CalibrationDocument local =
      export_test::FitDocument({"16328-8/16328-8_M100.csv"}, SurfaceMethod::kLocal);
  ASSERT_TRUE(WriteCalibrationMat(local, dir / "local.mat"));
  m = Mat_Open((dir / "local.mat").c_str(), MAT_ACC_RDONLY);
  ASSERT_NE(m, nullptr);
  top = Mat_VarRead(m, "probecal_calibration");
  ASSERT_NE(top, nullptr);
  matvar_t* l = F(F(top, "speeds"), "local");
  const std::size_t n = local.calibration.speeds[0].local->x().size();
  EXPECT_EQ(Size(F(l, "cp_yaw")), (std::pair<std::size_t, std::size_t>{n, 1}));
  EXPECT_EQ(Size(F(l, "values")), (std::pair<std::size_t, std::size_t>{n, 4}));
  EXPECT_EQ(Size(F(l, "neighbours")), (std::pair<std::size_t, std::size_t>{1, 4}));
  EXPECT_EQ(static_cast<const double*>(F(l, "values")->data)[n + 5],  // beta of point 6
            local.calibration.speeds[0].local->values()(5, 1));
  EXPECT_EQ(Size(F(F(top, "speeds"), "surfaces")), (std::pair<std::size_t, std::size_t>{0, 0}));
  Mat_VarFree(top);
  Mat_Close(m);
  fs::remove_all(dir);
}

TEST(MatErrors, NameThePath) {
  const fs::path dir = FreshDir("errors");
  auto missing = ReadCalibrationMat(dir / "none.mat");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().file, (dir / "none.mat").string());
  EXPECT_NE(missing.error().message.find("cannot open"), std::string::npos);
  auto directory = ReadCalibrationMat(dir);
  ASSERT_FALSE(directory);
  EXPECT_EQ(directory.error().file, dir.string());
  std::ofstream(dir / "junk.mat") << "this is not a MAT file, only text\n";
  auto junk = ReadCalibrationMat(dir / "junk.mat");
  ASSERT_FALSE(junk);
  EXPECT_EQ(junk.error().file, (dir / "junk.mat").string());
  EXPECT_NE(junk.error().message.find("not a MAT file"), std::string::npos);
  // A MAT file without the variable, and one with another schema version.
  mat_t* m = Mat_CreateVer((dir / "other.mat").c_str(), nullptr, MAT_FT_MAT5);
  ASSERT_NE(m, nullptr);
  double one = 1.0;
  std::size_t dims[2] = {1, 1};
  matvar_t* v = Mat_VarCreate("x", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, &one, 0);
  Mat_VarWrite(m, v, MAT_COMPRESSION_NONE);
  Mat_VarFree(v);
  const char* fields[] = {"schema", "schema_version", nullptr};
  matvar_t* s = Mat_VarCreateStruct2("probecal_calibration", 2, dims, fields);
  const char text[] = "probecal.calibration.mat";
  std::size_t tdims[2] = {1, std::strlen(text)};
  Mat_VarSetStructFieldByName(
      s, "schema", 0,
      Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UTF8, 2, tdims, const_cast<char*>(text), 0));
  double two = 2.0;
  Mat_VarSetStructFieldByName(s, "schema_version", 0,
                              Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, &two, 0));
  Mat_Close(m);
  auto no_var = ReadCalibrationMat(dir / "other.mat");
  ASSERT_FALSE(no_var);
  EXPECT_NE(no_var.error().message.find("probecal_calibration"), std::string::npos);
  m = Mat_CreateVer((dir / "v2.mat").c_str(), nullptr, MAT_FT_MAT5);
  Mat_VarWrite(m, s, MAT_COMPRESSION_ZLIB);
  Mat_VarFree(s);
  Mat_Close(m);
  auto v2 = ReadCalibrationMat(dir / "v2.mat");
  ASSERT_FALSE(v2);
  EXPECT_EQ(v2.error().file, (dir / "v2.mat").string());
  EXPECT_NE(v2.error().message.find("probecal_calibration.schema_version: version 2"),
            std::string::npos)
      << v2.error().message;
  fs::remove_all(dir);
}

TEST(MatErrors, AWrongFieldIsNamedByItsPath) {
  const CalibrationDocument doc = export_test::FitDocument(
      {"16328-8/16328-8_M100.csv", "16328-8/16328-8_M200.csv"}, SurfaceMethod::kPolynomial);
  const fs::path dir = FreshDir("field");
  ASSERT_TRUE(WriteCalibrationMat(doc, dir / "cal.mat"));
  mat_t* in = Mat_Open((dir / "cal.mat").c_str(), MAT_ACC_RDONLY);
  ASSERT_NE(in, nullptr);
  matvar_t* top = Mat_VarRead(in, "probecal_calibration");
  Mat_Close(in);
  ASSERT_NE(top, nullptr);
  // speeds(2).surfaces.beta_deg.exponents becomes a column: one column short.
  matvar_t* beta = F(F(F(top, "speeds"), "surfaces", 1), "beta_deg");
  std::vector<double> column(F(beta, "exponents")->dims[0], 0.0);
  std::size_t dims[2] = {column.size(), 1};
  Mat_VarFree(Mat_VarSetStructFieldByName(
      beta, "exponents", 0,
      Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, column.data(), 0)));
  mat_t* out = Mat_CreateVer((dir / "bad.mat").c_str(), nullptr, MAT_FT_MAT5);
  ASSERT_NE(out, nullptr);
  ASSERT_EQ(Mat_VarWrite(out, top, MAT_COMPRESSION_ZLIB), 0);
  Mat_Close(out);
  Mat_VarFree(top);
  auto r = ReadCalibrationMat(dir / "bad.mat");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().file, (dir / "bad.mat").string());
  const std::string want = "probecal_calibration.speeds(2).surfaces.beta_deg.exponents: is " +
                           std::to_string(column.size()) + "x1, expected " +
                           std::to_string(column.size()) + "x2";
  EXPECT_EQ(r.error().message, want);
  fs::remove_all(dir);
}

TEST(MatErrors, AFailedExportLeavesNothing) {
  CalibrationDocument doc =
      export_test::FitDocument({"16328-9/16328-9_M100.csv"}, SurfaceMethod::kPolynomial);
  const fs::path dir = FreshDir("failed");
  auto no_dir = WriteCalibrationMat(doc, dir / "missing" / "cal.mat");
  ASSERT_FALSE(no_dir);
  EXPECT_EQ(no_dir.error().file, (dir / "missing" / "cal.mat").string());
  doc.calibration.probe.notes = "latin-1 \xE9 is not UTF-8";
  auto bad_text = WriteCalibrationMat(doc, dir / "cal.mat");
  ASSERT_FALSE(bad_text);
  EXPECT_NE(bad_text.error().message.find("probe.notes"), std::string::npos);
  EXPECT_EQ(FileCount(dir), 0U);
  doc.calibration.probe.notes = "UTF-8 \xC2\xB0 and \xF0\x9F\x8C\xAC survive";
  ASSERT_TRUE(WriteCalibrationMat(doc, dir / "cal.mat"));
  auto back = ReadCalibrationMat(dir / "cal.mat");
  ASSERT_TRUE(back) << back.error().ToString();
  EXPECT_EQ(back->calibration.probe.notes, doc.calibration.probe.notes);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace probecal::calibration
