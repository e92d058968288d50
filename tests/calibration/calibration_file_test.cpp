// Calibration file (JSON): what is written reads back and applies bit-for-bit; malformed files
// give errors that name the file and the JSON member.
#include "probecal/calibration/calibration_file.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "probecal/core/apply_calibration.hpp"

namespace probecal::calibration {
namespace {

const std::string kDir = std::string(PROBECAL_TEST_DATA_DIR) + "/calibration/aeroprobe-nasa-16328";

FitResult FitFiles(const std::vector<std::string>& files, SurfaceMethod method) {
  std::vector<SpeedData> speeds;
  ProbeDescription probe;
  for (const auto& f : files) {
    auto pcf = ReadPcfFile(kDir + "/" + f);
    EXPECT_TRUE(pcf) << pcf.error().ToString();
    probe = ProbeFromPcf(*pcf);
    speeds.push_back(SpeedDataFromPcf(*pcf, probe.ports));
  }
  FitOptions o;
  o.method = method;
  auto fit = FitProbeCalibration(probe, speeds, o);
  EXPECT_TRUE(fit) << fit.error().ToString();
  return *fit;
}

void ExpectSameApply(const ProbeCalibration& a, const ProbeCalibration& b, const SpeedData& d) {
  auto fa = ApplyCalibration(a, d.validation.Series());
  auto fb = ApplyCalibration(b, d.validation.Series());
  ASSERT_TRUE(fa && fb);
  for (std::size_t i = 0; i < fa->size(); ++i) {
    EXPECT_EQ(fa->alpha_deg[i], fb->alpha_deg[i]);
    EXPECT_EQ(fa->beta_deg[i], fb->beta_deg[i]);
    EXPECT_EQ(fa->dynamic_pressure[i], fb->dynamic_pressure[i]);
    EXPECT_EQ(fa->speed[i], fb->speed[i]);
    EXPECT_EQ(fa->flags[i], fb->flags[i]);
  }
}

TEST(CalibrationFile, RoundTripAppliesBitForBit) {
  for (SurfaceMethod method : {SurfaceMethod::kPolynomial, SurfaceMethod::kLocal}) {
    const FitResult fit =
        FitFiles({"16328-8/16328-8_M100.csv", "16328-8/16328-8_M200.csv"}, method);
    Provenance prov;
    prov.software = "probecal test";
    prov.created_utc = "2026-12-12T00:00:00Z";
    prov.sources.push_back({"a.csv", "00ff", 12});
    const std::string text = WriteCalibrationJson(MakeDocument(fit, prov));
    auto doc = ParseCalibrationJson(text, "cal.json");
    ASSERT_TRUE(doc) << doc.error().ToString();
    EXPECT_EQ(doc->calibration.probe.serial, "16328-8");
    EXPECT_EQ(doc->calibration.speeds.size(), 2U);
    EXPECT_EQ(doc->calibration.speeds[0].methods[0], method);
    EXPECT_EQ(doc->provenance.sources.at(0).sha256, "00ff");
    ASSERT_TRUE(doc->validation);
    EXPECT_EQ(doc->validation->alpha_deg.rmse, fit.validation.alpha_deg.rmse);
    auto pcf = ReadPcfFile(kDir + "/16328-8/16328-8_M150.csv");
    ASSERT_TRUE(pcf);
    ExpectSameApply(fit.calibration, doc->calibration,
                    SpeedDataFromPcf(*pcf, fit.calibration.probe.ports));
    // Writing what was read gives the same text again: nothing is lost or rounded.
    EXPECT_EQ(WriteCalibrationJson(*doc), text);
  }
}

TEST(CalibrationFile, FitSummaryHasTheDocumentedKeys) {
  const FitResult fit = FitFiles({"16328-9/16328-9_M100.csv"}, SurfaceMethod::kPolynomial);
  const auto j = nlohmann::json::parse(FitSummaryJson(fit, "cal.json"));
  for (const char* out : {"alpha_deg", "beta_deg", "q_rel"}) {
    for (const char* stat : {"rmse", "max", "p95"}) {
      ASSERT_TRUE(j["validation"][out][stat].is_number()) << out << "." << stat;
    }
  }
  // Points flagged by the outlier pass (issue 21) are not fitted; together they are the file's 490.
  EXPECT_EQ(j["n_fit"].get<int>() + static_cast<int>(fit.speeds[0].flagged_fit.size()), 490);
  EXPECT_EQ(j["n_validation"], 95);
  EXPECT_TRUE(j["orders"]["alpha_deg"].is_number_integer());
  EXPECT_DOUBLE_EQ(j["validation"]["q_rel"]["rmse"].get<double>(), fit.validation.q_rel.rmse);
  EXPECT_LT(j["validation"]["q_rel"]["rmse"].get<double>(), 0.05);  // a fraction, not percent
}

void ExpectError(const std::string& text, const std::string& fragment) {
  auto doc = ParseCalibrationJson(text, "bad.json");
  ASSERT_FALSE(doc);
  EXPECT_EQ(doc.error().file, "bad.json");
  EXPECT_NE(doc.error().ToString().find(fragment), std::string::npos) << doc.error().ToString();
}

TEST(CalibrationFile, ErrorsNameTheMember) {
  const FitResult fit = FitFiles({"16328-9/16328-9_M100.csv"}, SurfaceMethod::kPolynomial);
  const std::string good = WriteCalibrationJson(MakeDocument(fit, {}));
  ExpectError("{ \"schema\": ", "invalid JSON");
  ExpectError("[]", "not a probecal calibration");
  auto j = nlohmann::json::parse(good);
  j["schema_version"] = 99;
  ExpectError(j.dump(), "version 99");
  j = nlohmann::json::parse(good);
  j["speeds"][0]["surfaces"]["beta_deg"].erase("order");
  ExpectError(j.dump(), "speeds[0].surfaces.beta_deg: missing member 'order'");
  j = nlohmann::json::parse(good);
  j["speeds"][0]["surfaces"]["alpha_deg"]["coefficients"].erase(0);
  ExpectError(j.dump(), "speeds[0].surfaces.alpha_deg");
  j = nlohmann::json::parse(good);
  j["probe"]["ports"]["left"] = 2;  // two roles on one hole
  ExpectError(j.dump(), "share one port");
  j = nlohmann::json::parse(good);
  j["coefficients"] = "five-hole-magic";
  ExpectError(j.dump(), "five-hole-magic");
  // Issue 21: per-output methods and the outlier pass's report fields.
  j = nlohmann::json::parse(good);
  j["speeds"][0]["method"] = "mixed";
  ExpectError(j.dump(), "speeds[0]: missing member 'methods'");
  j["speeds"][0]["methods"] = {
      {"alpha_deg", "local"}, {"beta_deg", "auto"}, {"cp_total", "poly"}, {"cp_static", "poly"}};
  ExpectError(j.dump(), "speeds[0].methods.beta_deg");
  j = nlohmann::json::parse(good);
  j["speeds"][0]["method"] = "auto";
  ExpectError(j.dump(), "speeds[0].method");
  j = nlohmann::json::parse(good);
  j["speed_reports"][0]["flagged_fit_points"] = {{{"line", 7}, {"alpha_deg", "x"}}};
  ExpectError(j.dump(), "flagged_fit_points[0]");
  j = nlohmann::json::parse(good);
  j["speed_reports"][0]["leave_one_out_rmse"].erase("cp_static");
  ExpectError(j.dump(), "leave_one_out_rmse.cp_static");
}

TEST(CalibrationFile, InvalidJsonReportsTheByteOffset) {
  auto doc = ParseCalibrationJson("{\"schema\": \"probecal.calibration\",, }", "x.json");
  ASSERT_FALSE(doc);
  EXPECT_GT(doc.error().offset, 30);
  EXPECT_NE(doc.error().ToString().find("x.json: byte"), std::string::npos);
}

}  // namespace
}  // namespace probecal::calibration
