// Tests for control/kf_estimator_factory.h: the factory's estimator of each
// type is the one built by hand from the same options and tick (the same
// estimates, bit for bit, on a synthetic contact), and options out of range
// are refused by IsValid with the rule, before any estimator is made.
#include "control/kf_estimator_factory.h"

#include <gtest/gtest.h>

#include "tests/control/synthetic_contact.h"

namespace mfstudy::control {
namespace {

std::vector<KfEstimate> Estimates(KfEstimator* e) {
  testing::SyntheticContact contact;
  contact.noise_sd_N = 0.02;
  std::vector<KfEstimate> out;
  for (const ContactSample& s : contact.Make(500)) out.push_back(e->Update(s));
  return out;
}

void ExpectSame(const std::vector<KfEstimate>& a,
                const std::vector<KfEstimate>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].k_f_N_per_m, b[i].k_f_N_per_m) << i;
    EXPECT_EQ(a[i].offset_N, b[i].offset_N) << i;
    EXPECT_EQ(a[i].status, b[i].status) << i;
  }
}

TEST(KfEstimatorFactoryTest, EachTypeIsItsEstimatorWithTheTick) {
  KfEstimatorOptions o;
  o.prior = {1500, 1000, 1};
  const double tick_s = 2e-3;
  for (KfEstimatorType type : kKfEstimatorTypes) {
    o.type = type;
    const std::unique_ptr<KfEstimator> made = MakeKfEstimator(o, tick_s);
    std::unique_ptr<KfEstimator> by_hand;
    switch (type) {
      case KfEstimatorType::kRls:
        by_hand = std::make_unique<RlsKfEstimator>(o.prior, o.rls);
        break;
      case KfEstimatorType::kKalman:
        by_hand =
            std::make_unique<KalmanKfEstimator>(o.prior, o.kalman, tick_s);
        break;
      case KfEstimatorType::kAdaptive:
        by_hand =
            std::make_unique<AdaptiveKfEstimator>(o.prior, o.adaptive, tick_s);
        break;
      case KfEstimatorType::kHuntCrossley:
        by_hand =
            std::make_unique<HuntCrossleyKfEstimator>(o.prior, o.hunt_crossley);
        break;
    }
    SCOPED_TRACE(std::string(ToString(type)));
    ExpectSame(Estimates(made.get()), Estimates(by_hand.get()));
  }
  // The tick is the one given: the Kalman filter's walk grows with it.
  o.type = KfEstimatorType::kKalman;
  o.kalman.k_f_walk_N_per_m_per_sqrt_s = 1000;
  const std::unique_ptr<KfEstimator> fast = MakeKfEstimator(o, 1e-3),
                                     slow = MakeKfEstimator(o, 1e-2);
  EXPECT_NE(Estimates(fast.get()).back().k_f_N_per_m,
            Estimates(slow.get()).back().k_f_N_per_m);
}

TEST(KfEstimatorFactoryTest, OptionsOutOfRangeAreRefusedWithTheRule) {
  struct Case {
    const char* rule;
    void (*change)(KfEstimatorOptions*);
  };
  const Case cases[] = {
      {"prior's k_f",
       [](KfEstimatorOptions* o) { o->prior.k_f_N_per_m = 0.5; }},
      {"prior's k_f",
       [](KfEstimatorOptions* o) { o->prior.k_f_N_per_m = 2e12; }},
      {"deviations", [](KfEstimatorOptions* o) { o->prior.offset_sd_N = 0; }},
      {"forgetting", [](KfEstimatorOptions* o) { o->rls.forgetting = 0; }},
      {"force_sd_N",
       [](KfEstimatorOptions* o) {
         o->type = KfEstimatorType::kKalman;
         o->kalman.force_sd_N = 0;
       }},
      {"gains",
       [](KfEstimatorOptions* o) {
         o->type = KfEstimatorType::kAdaptive;
         o->adaptive.gain_k_per_s = -1;
       }},
      {"exponent must be in [0.5, 3]",
       [](KfEstimatorOptions* o) {
         o->type = KfEstimatorType::kHuntCrossley;
         o->hunt_crossley.exponent = 3.5;
       }},
  };
  for (const Case& c : cases) {
    KfEstimatorOptions o;
    std::string why;
    ASSERT_TRUE(o.IsValid(&why)) << why;
    c.change(&o);
    EXPECT_FALSE(o.IsValid(&why)) << c.rule;
    EXPECT_NE(why.find(c.rule), std::string::npos) << why;
    EXPECT_THROW(MakeKfEstimator(o, 1e-3), std::invalid_argument) << c.rule;
  }
  // Another type's options are not read.
  KfEstimatorOptions o;
  o.kalman.force_sd_N = 0;
  EXPECT_TRUE(o.IsValid(nullptr));
}

}  // namespace
}  // namespace mfstudy::control
