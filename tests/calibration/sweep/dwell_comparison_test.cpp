// Issue #4 acceptance 2 on a small grid (the full grid is the bench command): adaptive dwell
// needs at least 3x less sweep time than the fixed 5 s dwell, for a validated alpha/beta RMSE no
// more than 10 % worse. Virtual time: the numbers are deterministic, not wall-clock timings.
#include <gtest/gtest.h>

#include "dwell_comparison.hpp"

namespace probecal::calibration {
namespace {

TEST(DwellComparison, AdaptiveIsThreeTimesFasterAndAsAccurate) {
  const auto folder =
      std::filesystem::temp_directory_path() / ("probecal-dwell-" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder);
  DwellSetup setup;
  setup.pitch = {-12.0, 12.0, 4.0};
  setup.yaw = {-12.0, 12.0, 4.0};
  setup.adaptive.target_sem = 2e-3;
  setup.adaptive.min_s = 0.3;
  setup.adaptive.max_s = 5.0;
  setup.adaptive.chunk_s = 0.2;
  setup.probe_pcf = std::string(PROBECAL_TEST_DATA_DIR) +
                    "/calibration/aeroprobe-nasa-16328/16328-11/16328-11_M150.csv";
  auto r = CompareDwellPolicies(setup, folder);
  std::filesystem::remove_all(folder);
  ASSERT_TRUE(r) << r.error().ToString();
  const double speedup = r->fixed.sweep_s / r->adaptive.sweep_s;
  EXPECT_GE(speedup, 3.0) << r->fixed.sweep_s << " s vs " << r->adaptive.sweep_s << " s";
  EXPECT_LE(r->adaptive.alpha_rmse_deg, 1.1 * r->fixed.alpha_rmse_deg);
  EXPECT_LE(r->adaptive.beta_rmse_deg, 1.1 * r->fixed.beta_rmse_deg);
  for (const DwellRun* run : {&r->fixed, &r->adaptive}) {
    std::printf(
        "%s: %d points, sweep %.0f s (settle %.0f s, dwell %.0f s), RMSE alpha %.4f beta "
        "%.4f deg\n",
        run == &r->fixed ? "fixed 5 s" : "adaptive", run->points, run->sweep_s, run->settle_s,
        run->dwell_s, run->alpha_rmse_deg, run->beta_rmse_deg);
  }
}

}  // namespace
}  // namespace probecal::calibration
