// Bench command for issue #4 acceptance 2 on the paper 001 grid (pitch -15..15, yaw -18..18,
// 1 deg, plus an offset validation grid): adaptive against fixed 5 s dwell on the simulated rig
// with a replayed real probe, in virtual time. Prints one line per policy; docs/PERFORMANCE.md.
//   probecal_sweep_dwell_bench [STEP_DEG]
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "../calibration/sweep/dwell_comparison.hpp"

int main(int argc, char** argv) {
  using namespace probecal::calibration;
  const double step = argc > 1 ? std::atof(argv[1]) : 1.0;
  DwellSetup setup;
  setup.pitch = {-15.0, 15.0, step};
  setup.yaw = {-18.0, 18.0, step};
  setup.adaptive.target_sem = 2e-3;
  setup.adaptive.min_s = 0.3;
  setup.adaptive.max_s = 5.0;
  setup.adaptive.chunk_s = 0.2;
  setup.probe_pcf = std::string(PROBECAL_TEST_DATA_DIR) +
                    "/calibration/aeroprobe-nasa-16328/16328-11/16328-11_M150.csv";
  const auto folder = std::filesystem::temp_directory_path() / "probecal-dwell-bench";
  std::filesystem::create_directories(folder);
  auto r = CompareDwellPolicies(setup, folder);
  std::filesystem::remove_all(folder);
  if (!r) {
    std::fprintf(stderr, "probecal_sweep_dwell_bench: %s\n", r.error().ToString().c_str());
    return 1;
  }
  for (const DwellRun* run : {&r->fixed, &r->adaptive}) {
    std::printf(
        "%-10s %5d points  sweep %7.0f s  settle %6.0f s  dwell %6.0f s  "
        "RMSE alpha %.4f beta %.4f deg\n",
        run == &r->fixed ? "fixed 5 s" : "adaptive", run->points, run->sweep_s, run->settle_s,
        run->dwell_s, run->alpha_rmse_deg, run->beta_rmse_deg);
  }
  std::printf("speed-up %.2fx; RMSE ratio alpha %.3f beta %.3f\n",
              r->fixed.sweep_s / r->adaptive.sweep_s,
              r->adaptive.alpha_rmse_deg / r->fixed.alpha_rmse_deg,
              r->adaptive.beta_rmse_deg / r->fixed.beta_rmse_deg);
  return 0;
}
