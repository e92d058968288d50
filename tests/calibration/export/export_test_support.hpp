// Shared by the export tests: calibrations fitted from the bundled Aeroprobe files (as
// `probecal fit` does), passed through the JSON calibration file first, and a bitwise check that
// two calibrations apply identically to a file's validation points.
#pragma once

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "probecal/calibration/calibration_file.hpp"
#include "probecal/calibration/fit.hpp"
#include "probecal/core/apply_calibration.hpp"

namespace probecal::calibration::export_test {

inline const std::string kDir =
    std::string(PROBECAL_TEST_DATA_DIR) + "/calibration/aeroprobe-nasa-16328";

struct Case {
  const char* name;
  SurfaceMethod method;
  std::vector<std::string> files;  // relative to kDir; several = one multi-speed calibration
};

inline void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

inline std::vector<Case> Cases() {
  return {{"poly_single", SurfaceMethod::kPolynomial, {"16328-8/16328-8_M100.csv"}},
          {"poly_multi",
           SurfaceMethod::kPolynomial,
           {"16328-8/16328-8_M100.csv", "16328-8/16328-8_M200.csv"}},
          {"local_single", SurfaceMethod::kLocal, {"16328-8/16328-8_M100.csv"}},
          {"local_multi",
           SurfaceMethod::kLocal,
           {"16328-8/16328-8_M100.csv", "16328-8/16328-8_M200.csv"}},
          // Issue 21: auto picks local/poly/local/local on this file, a mixed speed.
          {"auto_mixed", SurfaceMethod::kAuto, {"16328-1/16328-1_M200.csv"}}};
}

inline SpeedData LoadSpeed(const std::string& file) {
  auto pcf = ReadPcfFile(kDir + "/" + file);
  EXPECT_TRUE(pcf) << pcf.error().ToString();
  return SpeedDataFromPcf(*pcf, ProbeFromPcf(*pcf).ports);
}

// Fits like `probecal fit` (order auto) and returns the document as read back from its JSON
// calibration file, with provenance strings that need quoting in CSV.
inline CalibrationDocument FitDocument(const std::vector<std::string>& files,
                                       SurfaceMethod method) {
  std::vector<SpeedData> speeds;
  ProbeDescription probe;
  for (const auto& f : files) {
    auto pcf = ReadPcfFile(kDir + "/" + f);
    EXPECT_TRUE(pcf) << pcf.error().ToString();
    probe = ProbeFromPcf(*pcf);
    speeds.push_back(SpeedDataFromPcf(*pcf, probe.ports));
  }
  FitOptions options;
  options.method = method;
  auto fit = FitProbeCalibration(probe, speeds, options);
  EXPECT_TRUE(fit) << fit.error().ToString();
  Provenance prov;
  prov.software = "probecal 0.1.0";
  prov.created_utc = "2026-12-12T00:00:00Z";
  prov.command = "probecal fit --pcf \"a b.csv\",x\nsecond line";
  for (const auto& f : files) prov.sources.push_back({f, "00ff", 1234});
  CalibrationDocument doc = MakeDocument(*fit, prov);
  doc.warnings.push_back("a warning, with \"quotes\"");
  auto read = ParseCalibrationJson(WriteCalibrationJson(doc), "CAL.json");
  EXPECT_TRUE(read) << read.error().ToString();
  return *read;
}

inline std::uint64_t Bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// Every output column of ApplyCalibration equal bit for bit (NaN included).
inline void ExpectSameApply(const ProbeCalibration& a, const ProbeCalibration& b,
                            const CalibrationPoints& points) {
  auto fa = ApplyCalibration(a, points.Series());
  auto fb = ApplyCalibration(b, points.Series());
  ASSERT_TRUE(fa) << fa.error().ToString();
  ASSERT_TRUE(fb) << fb.error().ToString();
  ASSERT_EQ(fa->size(), fb->size());
  ASSERT_GT(fa->size(), 0U);
  const std::vector<double> FlowSolution::*columns[] = {&FlowSolution::alpha_deg,
                                                        &FlowSolution::beta_deg,
                                                        &FlowSolution::total_pressure,
                                                        &FlowSolution::static_pressure,
                                                        &FlowSolution::dynamic_pressure,
                                                        &FlowSolution::speed,
                                                        &FlowSolution::u,
                                                        &FlowSolution::v,
                                                        &FlowSolution::w};
  for (auto column : columns) {
    for (std::size_t i = 0; i < fa->size(); ++i) {
      ASSERT_EQ(Bits(((*fa).*column)[i]), Bits(((*fb).*column)[i])) << "sample " << i;
    }
  }
  EXPECT_EQ(fa->flags, fb->flags);
}

// The validation points of every file of the case (and M150 between two speeds).
inline std::vector<CalibrationPoints> ValidationSets(const Case& c) {
  std::vector<CalibrationPoints> sets;
  for (const auto& f : c.files) sets.push_back(LoadSpeed(f).validation);
  if (c.files.size() > 1) sets.push_back(LoadSpeed("16328-8/16328-8_M150.csv").validation);
  return sets;
}

}  // namespace probecal::calibration::export_test
