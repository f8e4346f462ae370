// Tests for data/studies/online_kf.json, the step experiments of the online
// stiffness estimators: after every change of the material, a run whose k̂_f
// is estimated online (RLS with covariance resetting) brings the normal
// force error back within 0.1 N within 1 s, and k̂_f within 5 % of the new
// stiffness; k̂_f fixed at the prior, wrong by more than 5 % after the
// change, does not; the offline fit of each segment finds its stiffness.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "study/config/config.h"
#include "study/run/metrics.h"
#include "study/run/runner.h"
#include "tests/study/run/log_replay.h"
#include "tests/test_utilities.h"

namespace mfstudy::study {
namespace {

class OnlineKfStudyTest : public ::testing::TestWithParam<const char*> {
 protected:
  static void SetUpTestSuite() {
    study_ = new StudyConfig(LoadStudy(std::string(MFSTUDY_SOURCE_DIR) +
                                       "/data/studies/online_kf.json"));
  }
  static void TearDownTestSuite() { delete study_; }

  // The run's metrics.k_f_estimate.segments, certification off (it is
  // tested elsewhere and changes no command).
  static nlohmann::json Segments(const std::string& run) {
    RunConfig cfg = testing::FindRun(*study_, GetParam(), run);
    cfg.controller.certify = false;
    const RunOutcome out = SimulateRun(cfg);
    EXPECT_NE(out.status, RunStatus::kFailed) << out.message;
    return ToJson(CalcRunMetrics(cfg, out))["k_f_estimate"]["segments"];
  }

  static StudyConfig* study_;
};
StudyConfig* OnlineKfStudyTest::study_ = nullptr;

TEST_P(OnlineKfStudyTest, AnEstimateRecoversTheForceWhereAFixedOneDoesNot) {
  const nlohmann::json online = Segments("rls_reset");
  const nlohmann::json fixed = Segments("fixed");
  ASSERT_GE(online.size(), 2u) << "no change of the material";
  ASSERT_EQ(online.size(), fixed.size());
  int wrong = 0;
  for (size_t i = 1; i < online.size(); ++i) {
    const nlohmann::json& s = online[i];
    EXPECT_TRUE(s["recovered"]) << "change " << i << ": " << s.dump();
    EXPECT_LE(s["force_within_band_after_s"].get<double>(), 1.0);
    EXPECT_TRUE(s["k_f_within_5pct_after_s"].is_number()) << i;
    const double k_true = fixed[i]["final_k_f_true_N_per_m"];
    const double k_fixed = fixed[i]["final_k_f_hat_N_per_m"];
    if (std::abs(k_fixed - k_true) > 0.05 * k_true) {
      ++wrong;
      EXPECT_FALSE(fixed[i]["recovered"])
          << "change " << i << ": " << fixed[i].dump();
    }
    // Ceres on the same log: the segment's stiffness within 1 %.
    const nlohmann::json fit = s["offline_fit"];
    EXPECT_LT(fit["relative_error"].get<double>(), 0.01) << fit.dump();
  }
  EXPECT_GE(wrong, 1) << "the fixed k̂_f was never wrong";
}

INSTANTIATE_TEST_SUITE_P(
    StepCases, OnlineKfStudyTest,
    ::testing::Values("press_soft_to_hard", "press_hard_to_soft",
                      "press_soft_to_hard_2dec", "press_hard_to_soft_2dec",
                      "line_soft_to_hard", "line_hard_to_soft",
                      "line_soft_to_hard_2dec", "line_hard_to_soft_2dec",
                      "line_two_materials", "press_hunt_crossley"));

}  // namespace
}  // namespace mfstudy::study
