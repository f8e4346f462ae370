// A reduced stability map of data/studies/stability.json on the prescribed
// plant: for each rate and delay, the runs within two grid steps of the
// loop model's boundary. The simulated boundary must lie within one grid
// step of the closed form, and the converging runs' measured growth rates
// must match the model's.
#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "control/force_loop_model.h"
#include "study/case_report/sweep_report.h"
#include "study/config/config.h"
#include "study/run/runner.h"

namespace mfstudy::study {
namespace {

// The study's grid: 8 ratios per decade.
const double kStep = std::pow(10.0, 1.0 / 8);

double Ratio(const RunConfig& c) {
  return c.plant.contact.stiffness_N_per_m / c.controller.k_f_N_per_m;
}

int Delay(const RunConfig& c) {
  return c.delay.command_ticks + c.delay.measurement_ticks;
}

// r where a = r k Δt reaches 2 sin(π / (2 (2d + 1))).
double AnalyticBoundary(const RunConfig& c) {
  return control::CalcIdealCriticalGain(Delay(c)) / (c.gains.k * c.tick_s());
}

TEST(StabilityStudyTest, PrescribedBoundaryIsTheAnalyticOne) {
  const StudyConfig study = LoadStudy(std::string(MFSTUDY_SOURCE_DIR) +
                                      "/data/studies/stability.json");
  std::vector<RunConfig> configs;
  for (const RunConfig& c : study.runs) {
    if (c.case_name != "prescribed_1khz" && c.case_name != "prescribed_100hz")
      continue;
    const double r = Ratio(c), boundary = AnalyticBoundary(c);
    if (r < boundary / (2.01 * kStep) || r > boundary * 2.01 * kStep) continue;
    configs.push_back(c);
    configs.back().controller.certify = false;
  }
  ASSERT_GE(configs.size(), 32u);
  std::vector<RunOutcome> outcomes(configs.size());
  auto work = [&](size_t first) {
    for (size_t i = first; i < configs.size(); i += 2)
      outcomes[i] = SimulateRun(configs[i]);
  };
  std::thread other(work, 1);
  work(0);
  other.join();

  int rates_checked = 0;
  for (const std::string rate : {"prescribed_1khz", "prescribed_100hz"}) {
    std::vector<StabilityCell> cells;
    for (size_t i = 0; i < configs.size(); ++i) {
      if (configs[i].case_name != rate) continue;
      const auto& f = outcomes[i].metrics.force_stability;
      ASSERT_TRUE(f) << configs[i].run_name;
      cells.push_back({Ratio(configs[i]), Delay(configs[i]), f->verdict,
                       f->predicted
                           ? std::optional(f->predicted->critical_ratio)
                           : std::nullopt});
      // A converging run whose decay spans three windows or more: its
      // measured rate against the model's root at its ratio.
      ASSERT_TRUE(f->predicted);
      const double window_s = f->window_ticks * configs[i].tick_s();
      if (f->verdict == StabilityVerdict::kConverging &&
          -f->predicted->growth_rate_per_s * 3 * window_s < std::log(1e3)) {
        EXPECT_NEAR(f->growth_rate_per_s, f->predicted->growth_rate_per_s,
                    0.2 * std::abs(f->predicted->growth_rate_per_s))
            << configs[i].run_name;
        ++rates_checked;
      }
    }
    const std::vector<StabilityRow> rows = CalcStabilityRows(cells);
    ASSERT_EQ(rows.size(), 4u) << rate;
    for (const StabilityRow& row : rows) {
      const double tick_s = rate == "prescribed_1khz" ? 1e-3 : 1e-2;
      const double boundary =
          control::CalcIdealCriticalGain(row.delay_ticks) / (8 * tick_s);
      ASSERT_TRUE(row.predicted_critical_ratio);
      EXPECT_NEAR(*row.predicted_critical_ratio, boundary, 1e-6 * boundary);
      ASSERT_TRUE(row.last_converging_ratio) << rate << " " << row.delay_ticks;
      ASSERT_TRUE(row.first_not_converging_ratio)
          << rate << " " << row.delay_ticks;
      // The simulated boundary: the first ratio that did not converge. Just
      // below the model's, the slowest modes may not have settled in 2 s.
      EXPECT_GE(*row.first_not_converging_ratio, boundary / kStep / 1.0001)
          << rate << " " << row.delay_ticks;
      EXPECT_LE(*row.first_not_converging_ratio, boundary * kStep * 1.0001)
          << rate << " " << row.delay_ticks;
      EXPECT_LT(*row.last_converging_ratio, *row.first_not_converging_ratio);
    }
  }
  EXPECT_GE(rates_checked, 8);
}

}  // namespace
}  // namespace mfstudy::study
