// Calibration versions and frequency responses in the probe library: numbering per probe, the
// stored document read back and re-written byte for byte, latest / explicit / missing versions,
// the sweeps a calibration came from, and frequency-response round trips.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "probecal/calibration/calibration_file.hpp"
#include "probecal/calibration/fit.hpp"
#include "probecal/calibration/pcf_reader.hpp"
#include "probecal/calibration/probe_store.hpp"
#include "store_test_support.hpp"

namespace probecal::calibration {
namespace {

using store_test::OpenStore;
using store_test::TempDir;

// A real calibration: fit one PCF file the way `probecal fit` does.
CalibrationDocument FitDocument(const std::string& file, int order, const std::string& created) {
  auto pcf = ReadPcfFile(store_test::kPcfDir + "/" + file);
  EXPECT_TRUE(pcf) << pcf.error().ToString();
  const ProbeDescription probe = ProbeFromPcf(*pcf);
  FitOptions options;
  options.method = SurfaceMethod::kPolynomial;
  options.order = order;
  auto fit = FitProbeCalibration(probe, {SpeedDataFromPcf(*pcf, probe.ports)}, options);
  EXPECT_TRUE(fit) << fit.error().ToString();
  Provenance provenance;
  provenance.software = "probecal test";
  provenance.created_utc = created;
  provenance.command = "probecal fit --pcf " + file;
  provenance.sources.push_back({file, std::string(64, 'a'), 61264});
  return MakeDocument(*fit, provenance);
}

class ProbeStoreCalibrations : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    kirk_v1_ = new CalibrationDocument(
        FitDocument("16328-11/16328-11_M150.csv", 3, "2026-12-01T10:00:00Z"));
    kirk_v2_ = new CalibrationDocument(
        FitDocument("16328-11/16328-11_M150.csv", 5, "2026-12-02T10:00:00Z"));
    spock_v1_ =
        new CalibrationDocument(FitDocument("16328-8/16328-8_M100.csv", 4, "2026-12-03T10:00:00Z"));
  }
  static void TearDownTestSuite() {
    delete kirk_v1_;
    delete kirk_v2_;
    delete spock_v1_;
  }

  void SetUp() override {
    store_.emplace(OpenStore(dir_.path() / "library.db"));
    auto kirk = store_->AddProbe(store_test::Probe("Kirk", "16328-11"));
    auto spock = store_->AddProbe(store_test::Probe("Spock", "16328-8"));
    ASSERT_TRUE(kirk && spock);
    kirk_ = kirk->id;
    spock_ = spock->id;
  }

  ProbeStore& store() { return *store_; }

  std::int64_t NewSweep(std::int64_t probe_id) {
    SweepRecord s;
    s.probe_id = probe_id;
    s.source = "rig";
    auto created = store_->CreateSweep(s);
    EXPECT_TRUE(created);
    return created ? created->id : 0;
  }

  static CalibrationDocument* kirk_v1_;
  static CalibrationDocument* kirk_v2_;
  static CalibrationDocument* spock_v1_;
  TempDir dir_;
  std::optional<ProbeStore> store_;
  std::int64_t kirk_ = 0;
  std::int64_t spock_ = 0;
};

CalibrationDocument* ProbeStoreCalibrations::kirk_v1_ = nullptr;
CalibrationDocument* ProbeStoreCalibrations::kirk_v2_ = nullptr;
CalibrationDocument* ProbeStoreCalibrations::spock_v1_ = nullptr;

TEST_F(ProbeStoreCalibrations, VersionsAreNumberedPerProbe) {
  const std::int64_t sweep = NewSweep(kirk_);
  auto k1 = store().AddCalibration(kirk_, *kirk_v1_, {sweep, sweep});
  ASSERT_TRUE(k1) << k1.error().ToString();
  auto s1 = store().AddCalibration(spock_, *spock_v1_, {});
  ASSERT_TRUE(s1) << s1.error().ToString();
  auto k2 = store().AddCalibration(kirk_, *kirk_v2_, {sweep});
  ASSERT_TRUE(k2) << k2.error().ToString();
  EXPECT_EQ(k1->version, 1);
  EXPECT_EQ(s1->version, 1);
  EXPECT_EQ(k2->version, 2);
  EXPECT_EQ(k1->sweep_ids, std::vector<std::int64_t>{sweep});

  auto kirk = store().ListCalibrations(kirk_);
  ASSERT_TRUE(kirk);
  ASSERT_EQ(kirk->size(), 2U);
  EXPECT_EQ((*kirk)[0].version, 1);
  EXPECT_EQ((*kirk)[1].version, 2);
  auto spock = store().ListCalibrations(spock_);
  ASSERT_TRUE(spock);
  ASSERT_EQ(spock->size(), 1U);
  EXPECT_EQ(spock->front().version, 1);
  EXPECT_EQ(spock->front().probe_id, spock_);
}

TEST_F(ProbeStoreCalibrations, StoredDocumentReadsBackAndRewritesByteForByte) {
  const std::int64_t sweep = NewSweep(kirk_);
  ASSERT_TRUE(store().AddCalibration(kirk_, *kirk_v1_, {sweep}));
  auto got = store().GetCalibration(kirk_, 1);
  ASSERT_TRUE(got) << got.error().ToString();
  const std::string written = WriteCalibrationJson(*kirk_v1_);
  EXPECT_EQ(got->document_json, written);
  auto parsed = ParseCalibrationJson(got->document_json, "store");
  ASSERT_TRUE(parsed) << parsed.error().ToString();
  EXPECT_EQ(WriteCalibrationJson(*parsed), got->document_json);
  EXPECT_EQ(parsed->calibration.probe.serial, "16328-11");

  // Denormalised columns.
  EXPECT_EQ(got->method, "poly");
  EXPECT_EQ(got->definition, "treaster-yocum");
  EXPECT_EQ(got->software, "probecal test");
  EXPECT_EQ(got->created_utc, "2026-12-01T10:00:00Z");
  EXPECT_EQ(got->sweep_ids, std::vector<std::int64_t>{sweep});
  const auto orders = nlohmann::json::parse(got->orders_json);
  ASSERT_TRUE(orders.is_array());
  ASSERT_EQ(orders.size(), 1U);
  EXPECT_EQ(orders[0]["alpha_deg"], 3);
  EXPECT_EQ(orders[0]["cp_static"], 3);
  EXPECT_DOUBLE_EQ(orders[0]["mach_nominal"].get<double>(), 0.15);
  const auto validation = nlohmann::json::parse(got->validation_json);
  EXPECT_EQ(validation["n_points"], kirk_v1_->validation->n_points);
  EXPECT_EQ(validation["alpha_deg"]["rmse"].get<double>(), kirk_v1_->validation->alpha_deg.rmse);
}

TEST_F(ProbeStoreCalibrations, LatestExplicitAndMissingVersions) {
  ASSERT_TRUE(store().AddCalibration(kirk_, *kirk_v1_, {}));
  ASSERT_TRUE(store().AddCalibration(kirk_, *kirk_v2_, {}));
  ASSERT_TRUE(store().AddCalibration(spock_, *spock_v1_, {}));

  auto latest = store().GetCalibration(kirk_);
  ASSERT_TRUE(latest);
  EXPECT_EQ(latest->version, 2);
  EXPECT_EQ(latest->document_json, WriteCalibrationJson(*kirk_v2_));
  auto first = store().GetCalibration(kirk_, 1);
  ASSERT_TRUE(first);
  EXPECT_EQ(first->version, 1);
  EXPECT_EQ(first->document_json, WriteCalibrationJson(*kirk_v1_));
  auto spock = store().GetCalibration(spock_);
  ASSERT_TRUE(spock);
  EXPECT_EQ(spock->version, 1);

  auto missing = store().GetCalibration(kirk_, 3);
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(missing.error().message,
            "probe 'Kirk' has no calibration version 3 (versions 1..2 exist)");
  auto mccoy = store().AddProbe(store_test::Probe("McCoy"));
  ASSERT_TRUE(mccoy);
  auto none = store().GetCalibration(mccoy->id);
  ASSERT_FALSE(none);
  EXPECT_EQ(none.error().message, "probe 'McCoy' has no calibrations");
  EXPECT_FALSE(store().GetCalibration(mccoy->id + 50));
}

TEST_F(ProbeStoreCalibrations, SweepsMustBelongToTheProbe) {
  const std::int64_t spock_sweep = NewSweep(spock_);
  auto wrong = store().AddCalibration(kirk_, *kirk_v1_, {spock_sweep});
  ASSERT_FALSE(wrong);
  EXPECT_NE(wrong.error().message.find("belongs to another probe"), std::string::npos);
  auto missing = store().AddCalibration(kirk_, *kirk_v1_, {spock_sweep + 100});
  ASSERT_FALSE(missing);
  // Nothing was stored, so the next calibration is still version 1.
  auto ok = store().AddCalibration(kirk_, *kirk_v1_, {});
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->version, 1);
  EXPECT_FALSE(store().AddCalibration(kirk_, CalibrationDocument{}, {}));
}

TEST_F(ProbeStoreCalibrations, FrequencyResponseRoundTrip) {
  auto none = store().LatestFrequencyResponse(kirk_);
  ASSERT_TRUE(none);
  EXPECT_FALSE(none->has_value());

  FrequencyResponse first;
  first.natural_frequency_hz = 61.25;
  first.damping_ratio = 0.42;
  first.delay_s = 0.0012;
  first.gain = 0.998;
  first.natural_frequency_sigma_hz = 0.3;
  first.damping_ratio_sigma = 0.01;
  first.delay_sigma_s = kNaN;  // not resolved by the fit
  first.rms_residual = 0.7;
  first.samples = 4096;
  first.source = "step-2026-12-01.csv";
  first.step_size = 250.0;
  first.step_size_sigma = 0.5;
  first.gain_sigma = kNaN;
  first.bandwidth_hz = 71.5;
  first.column = "P1[Pa]";
  FrequencyResponse second = first;
  second.natural_frequency_hz = 58.5;
  second.source = "simulator";
  ASSERT_TRUE(store().SaveFrequencyResponse(kirk_, first));
  ASSERT_TRUE(store().SaveFrequencyResponse(kirk_, second));
  auto latest = store().LatestFrequencyResponse(kirk_);
  ASSERT_TRUE(latest);
  ASSERT_TRUE(latest->has_value());
  const FrequencyResponse& r = **latest;
  EXPECT_EQ(r.natural_frequency_hz, 58.5);
  EXPECT_EQ(r.damping_ratio, 0.42);
  EXPECT_EQ(r.delay_s, 0.0012);
  EXPECT_EQ(r.gain, 0.998);
  EXPECT_EQ(r.natural_frequency_sigma_hz, 0.3);
  EXPECT_EQ(r.damping_ratio_sigma, 0.01);
  EXPECT_TRUE(std::isnan(r.delay_sigma_s));
  EXPECT_EQ(r.rms_residual, 0.7);
  EXPECT_EQ(r.samples, 4096);
  EXPECT_EQ(r.source, "simulator");
  EXPECT_EQ(r.step_size, 250.0);
  EXPECT_EQ(r.step_size_sigma, 0.5);
  EXPECT_TRUE(std::isnan(r.gain_sigma));
  EXPECT_EQ(r.bandwidth_hz, 71.5);
  EXPECT_EQ(r.column, "P1[Pa]");
  auto spock = store().LatestFrequencyResponse(spock_);
  ASSERT_TRUE(spock);
  EXPECT_FALSE(spock->has_value());
  EXPECT_FALSE(store().SaveFrequencyResponse(spock_ + 99, first));
}

}  // namespace
}  // namespace probecal::calibration
