// Tests for study/run/stiffness_segments.h on a hand-made run whose every
// answer is known by construction: a first contact, a step, a ramp, a loss
// of contact and a landing on another material; the times after each change,
// the recovery verdicts, the RMS errors, the claimed-deviation coverage, and
// the offline fit, which on exact data must return each segment's stiffness.
#include "study/run/stiffness_segments.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace mfstudy::study {
namespace {

// The segments as results.json has them.
nlohmann::json AsJson(const StiffnessSegments& segments) {
  nlohmann::json list = nlohmann::json::array();
  for (const StiffnessSegment& s : segments.segments())
    list.push_back(ToJson(s));
  return list;
}

// One tick of the run at t = i ms.
struct Tick {
  double k_material;  // 0: out of contact
  double error_N;
  double k_hat;
  double k_hat_sd = std::numeric_limits<double>::quiet_NaN();
  bool beyond_bound = false;
};

Tick At(int i) {
  const double t = i * 1e-3;
  if (i < 100) return {0, 2.0, 1000};                       // approach
  if (i < 3000) return {1000, t < 0.3 ? 1.0 : 0.05, 1000};  // first contact
  if (i < 5000)                                             // a step to 5000
    return {5000, t < 3.5 ? 2.0 : 0.05, t < 3.2 ? 1000.0 : 5000.0, 10.0,
            i >= 3100 && i < 3150};
  if (i < 5100) return {5000 + 30.0 * (i - 4999), 0.5, 5000};  // a ramp
  if (i < 6000) return {8000, 0.5, 5000};
  if (i < 6200) return {0, 2.0, 5000};     // contact lost
  if (i < 6400) return {8000, 0.5, 5000};  // back on the same material
  if (i < 6500) return {0, 2.0, 5000};     // lost again
  return {1000, 0.01, 1000};               // landed on another one
}

TEST(StiffnessSegmentsTest, EveryChangeIsFoundAndMeasuredFromItsEnd) {
  RunConfig cfg;
  cfg.plant.contact.law = model::ContactLaw::kLinear;
  StiffnessSegments segments(cfg);
  for (int i = 0; i < 7000; ++i) {
    const Tick k = At(i);
    TickRecord r;
    r.t_s = i * 1e-3;
    r.k_material = r.k_f_true_N_per_m = k.k_material;
    r.depth_m =
        k.k_material > 0 ? 2e-3 * (1 + 0.2 * std::sin(2 * M_PI * r.t_s)) : 0;
    r.force_N = k.k_material * r.depth_m;
    r.normal_force_error_N = k.error_N;
    r.k_f_hat_N_per_m = k.k_hat;
    r.k_f_hat_sd_N_per_m = k.k_hat_sd;
    segments.Add(r, k.beyond_bound);
  }
  const nlohmann::json s = AsJson(segments);
  ASSERT_EQ(s.size(), 4u) << s.dump(1);

  EXPECT_TRUE(s[0]["from_k_material"].is_null());
  EXPECT_DOUBLE_EQ(s[0]["start_s"], 0.1);
  EXPECT_NEAR(s[0]["force_within_band_after_s"].get<double>(), 0.2, 1e-12);
  EXPECT_TRUE(s[0]["recovered"]);
  EXPECT_NEAR(s[0]["k_f_within_5pct_after_s"].get<double>(), 0, 1e-12);

  EXPECT_DOUBLE_EQ(s[1]["start_s"], 3.0);
  EXPECT_DOUBLE_EQ(s[1]["change_end_s"], 3.0);
  EXPECT_DOUBLE_EQ(s[1]["end_s"], 4.999);
  EXPECT_EQ(s[1]["from_k_material"], 1000);
  EXPECT_EQ(s[1]["to_k_material"], 5000);
  EXPECT_NEAR(s[1]["force_within_band_after_s"].get<double>(), 0.5, 1e-12);
  EXPECT_TRUE(s[1]["recovered"]);
  EXPECT_NEAR(s[1]["k_f_within_5pct_after_s"].get<double>(), 0.2, 1e-12);
  EXPECT_EQ(s[1]["max_normal_force_error_N"], 2.0);
  // The transient is [3, 4) s: 500 ticks at 2 N, 500 at 0.05 N; then 0.05 N.
  EXPECT_NEAR(s[1]["transient_rms_N"].get<double>(),
              std::sqrt((500 * 4.0 + 500 * 0.0025) / 1000), 1e-12);
  EXPECT_NEAR(s[1]["after_rms_N"].get<double>(), 0.05, 1e-12);
  EXPECT_EQ(s[1]["beyond_bound_ticks"], 50);
  // k̂ within 2σ = 20 N/m of the truth from 3.2 s: 1800 of 2000 ticks.
  EXPECT_NEAR(s[1]["within_2sd_fraction"].get<double>(), 0.9, 1e-12);

  // The ramp is one change, measured from its last tick; the loss and the
  // landing on the same material are not changes.
  EXPECT_DOUBLE_EQ(s[2]["start_s"], 5.0);
  EXPECT_DOUBLE_EQ(s[2]["change_end_s"], 5.099);
  EXPECT_EQ(s[2]["from_k_material"], 5000);
  EXPECT_EQ(s[2]["to_k_material"], 8000);
  EXPECT_TRUE(s[2]["force_within_band_after_s"].is_null());
  EXPECT_FALSE(s[2]["recovered"]);
  EXPECT_TRUE(s[2]["k_f_within_5pct_after_s"].is_null());

  // Landing on another material after a loss is a change.
  EXPECT_DOUBLE_EQ(s[3]["start_s"], 6.5);
  EXPECT_EQ(s[3]["from_k_material"], 8000);
  EXPECT_EQ(s[3]["to_k_material"], 1000);
  EXPECT_NEAR(s[3]["force_within_band_after_s"].get<double>(), 0, 1e-12);
  EXPECT_TRUE(s[3]["recovered"]);

  // On exact data the offline fit returns each segment's stiffness.
  const double truth[] = {1000, 5000, 8000, 1000};
  for (int i = 0; i < 4; ++i) {
    const nlohmann::json fit = s[i]["offline_fit"];
    EXPECT_EQ(fit["law"], "linear");
    EXPECT_EQ(fit["status"], "converged") << i;
    EXPECT_NEAR(fit["k_f_N_per_m"].get<double>(), truth[i], 1e-6 * truth[i])
        << i;
  }
}

// A run that never touches has no segment; a Hunt–Crossley material's fit
// is reported as its tangent stiffness n k δ̄ⁿ⁻¹ at the mean depth.
TEST(StiffnessSegmentsTest, NoContactNoSegmentAndHuntCrossleyAsTangent) {
  RunConfig cfg;
  cfg.plant.contact.law = model::ContactLaw::kHuntCrossley;
  cfg.plant.contact.exponent = 1.5;
  StiffnessSegments none(cfg);
  TickRecord r;
  r.normal_force_error_N = 2;
  for (int i = 0; i < 100; ++i) {
    r.t_s = i * 1e-3;
    none.Add(r, false);
  }
  EXPECT_TRUE(AsJson(none).empty());

  StiffnessSegments hc(cfg);
  const double k = 2e4;
  double depth_sum = 0;
  for (int i = 0; i < 3000; ++i) {
    r.t_s = i * 1e-3;
    r.depth_m = 2e-3 * (1 + 0.3 * std::sin(2 * M_PI * r.t_s));
    r.depth_rate_m_per_s = 2e-3 * 0.3 * 2 * M_PI * std::cos(2 * M_PI * r.t_s);
    r.k_material = k;
    r.k_f_true_N_per_m = 1.5 * k * std::sqrt(r.depth_m);
    r.force_N = k * std::pow(r.depth_m, 1.5);
    depth_sum += r.depth_m;
    hc.Add(r, false);
  }
  const nlohmann::json fit = AsJson(hc).at(0).at("offline_fit");
  EXPECT_EQ(fit["law"], "hunt_crossley");
  const double tangent = 1.5 * k * std::sqrt(depth_sum / 3000);
  EXPECT_NEAR(fit["k_f_N_per_m"].get<double>(), tangent, 1e-4 * tangent)
      << fit.dump();
}

}  // namespace
}  // namespace mfstudy::study
