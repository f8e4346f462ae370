// Tests for model/contact_law.h: the laws against their closed forms, one
// spelling of each name, and the parameter rules.
#include "model/contact_law.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mfstudy::model {
namespace {

TEST(ContactLawTest, ForcesFollowTheirFormulas) {
  const double k = 2000, c = 50, n = 1.5, d = 1e-3, v = 0.02;
  EXPECT_DOUBLE_EQ(CalcLawForce(ContactLaw::kLinear, k, c, n, d, v), k * d);
  EXPECT_DOUBLE_EQ(CalcLawForce(ContactLaw::kKelvinVoigt, k, c, n, d, v),
                   k * d + c * v);
  EXPECT_DOUBLE_EQ(CalcLawForce(ContactLaw::kHuntCrossley, k, c, n, d, v),
                   k * std::pow(d, n) * (1 + c / k * v));
  for (ContactLaw law : kContactLaws) {
    EXPECT_EQ(CalcLawForce(law, k, c, n, -d, v), 0.0);    // out of contact
    EXPECT_GE(CalcLawForce(law, k, c, n, d, -1e3), 0.0);  // pushes only
  }
}

TEST(ContactLawTest, NamesRoundTripAndHaveOneSpelling) {
  for (ContactLaw law : kContactLaws)
    EXPECT_EQ(ParseContactLaw(ToString(law)), law);
  EXPECT_FALSE(ParseContactLaw("kelvin-voigt"));
  EXPECT_EQ(ContactLawNameList(), "linear, kelvin_voigt, hunt_crossley");
}

TEST(ContactLawTest, IsValidNamesTheKey) {
  std::string error;
  ContactParams p;
  EXPECT_TRUE(p.IsValid(&error));
  p.stiffness_N_per_m = 0;  // the plant once allowed 0, the reader did not
  EXPECT_FALSE(p.IsValid(&error));
  EXPECT_EQ(error.rfind("stiffness_N_per_m: ", 0), 0u) << error;
  p = ContactParams{};
  p.friction_regularization_m_per_s = NAN;
  EXPECT_FALSE(p.IsValid(&error));
  EXPECT_EQ(error.rfind("friction_regularization_m_per_s: ", 0), 0u) << error;
}

// The stiffness in time and space: steps and ramps from the value before
// them, a region's own stiffness inside its box whatever the time; a schedule
// out of order or a box inside out is refused.
TEST(ContactLawTest, StiffnessSchedulesAndRegions) {
  ContactParams p;
  p.stiffness_N_per_m = 1000;
  p.stiffness_schedule = {{2.0, 10000, 0}, {5.0, 2000, 2.0}};
  const Eigen::Vector3d here(0.3, 0, 0);
  EXPECT_EQ(CalcStiffness(p, 0.0, here), 1000);
  EXPECT_EQ(CalcStiffness(p, 1.999, here), 1000);
  EXPECT_EQ(CalcStiffness(p, 2.0, here), 10000);
  EXPECT_EQ(CalcStiffness(p, 5.0, here), 10000);
  EXPECT_NEAR(CalcStiffness(p, 6.0, here), 6000, 1e-9);  // half way down
  EXPECT_EQ(CalcStiffness(p, 7.0, here), 2000);
  EXPECT_EQ(CalcStiffness(p, 100.0, here), 2000);
  p.stiffness_regions = {
      {Eigen::Vector3d(0.2, -1, -1), Eigen::Vector3d(0.4, 1, 1), 300}};
  EXPECT_EQ(CalcStiffness(p, 6.0, here), 300);
  EXPECT_NEAR(CalcStiffness(p, 6.0, Eigen::Vector3d(0.5, 0, 0)), 6000, 1e-9);
  std::string error;
  EXPECT_TRUE(p.IsValid(&error)) << error;
  ContactParams bad = p;
  bad.stiffness_schedule = {{5.0, 2000, 0}, {2.0, 3000, 0}};
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("in order"), std::string::npos) << error;
  bad = p;
  bad.stiffness_regions[0].max_W.x() = 0.1;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("min_m must be <= max_m"), std::string::npos) << error;
}

}  // namespace
}  // namespace mfstudy::model
