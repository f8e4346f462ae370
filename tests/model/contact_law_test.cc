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

}  // namespace
}  // namespace mfstudy::model
