// Tests for study/identify/identify.h: seeded synthetic contacts of each law with 1 %
// force noise (estimates, ±2σ coverage, model selection) and every bad log.
#include "study/identify/identify.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace mfstudy::study {
namespace {

using model::ContactLaw;

struct Truth {
  ContactLaw law;
  double k, offset, c, n;
};

double LawForce(const Truth& t, double depth, double rate) {
  const double d = depth - t.offset;
  if (d <= 0) return 0.0;
  if (t.law == ContactLaw::kLinear) return t.k * d;
  if (t.law == ContactLaw::kKelvinVoigt)
    return std::max(0.0, t.k * d + t.c * rate);
  return std::max(0.0, t.k * std::pow(d, t.n) + t.c * std::pow(d, t.n) * rate);
}

// 2 s of a 2 Hz pressing cycle: depth from 1 mm above the surface to 3 mm in,
// multiplicative 1 % Gaussian force noise. Hunt–Crossley's four correlated
// unknowns need 10 kHz sampling for 1 % estimates; the others 1 kHz.
ContactLog Synthetic(const Truth& truth, std::uint32_t seed,
                     int samples = 2000) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.01);
  ContactLog log;
  log.source = "synthetic";
  for (int i = 0; i < samples; ++i) {
    const double t = 2.0 * i / samples, w = 2 * M_PI * 2.0;
    const double depth = truth.offset - 0.001 + 0.002 * (1 + std::sin(w * t));
    const double rate = 0.002 * w * std::cos(w * t);
    log.t_s.push_back(t);
    log.depth_m.push_back(depth);
    log.depth_rate_m_per_s.push_back(rate);
    log.force_N.push_back(LawForce(truth, depth, rate) * (1 + noise(rng)));
  }
  return log;
}

const Truth kTruths[] = {{ContactLaw::kLinear, 2000.0, 0.001, 0.0, 1.0},
                         {ContactLaw::kKelvinVoigt, 2000.0, 0.001, 50.0, 1.0},
                         {ContactLaw::kHuntCrossley, 2e5, 0.001, 2e6, 1.5}};

int Samples(const Truth& t) {
  return t.law == ContactLaw::kHuntCrossley ? 20000 : 2000;
}

class IdentifyLawTest : public ::testing::TestWithParam<Truth> {};

TEST_P(IdentifyLawTest, EstimatesCoverageAndModelChoice) {
  const Truth truth = GetParam();
  int covered = 0, trials = 100;
  std::map<std::string, double> truth_values = {{"k", truth.k},
                                                {"offset", truth.offset}};
  if (truth.law != ContactLaw::kLinear) truth_values["c"] = truth.c;
  if (truth.law == ContactLaw::kHuntCrossley) truth_values["n"] = truth.n;
  for (int trial = 0; trial < trials; ++trial) {
    const ContactLog log = Synthetic(truth, 1000 + trial, Samples(truth));
    const LawFit fit = FitContactLaw(log, truth.law, IdentifyOptions{});
    ASSERT_EQ(fit.status, LawFit::Status::kConverged) << fit.message;
    bool all_in = true;
    for (const auto& [name, value] : truth_values) {
      const auto [est, se] = fit.parameters.at(name);
      EXPECT_NEAR(est, value, 0.01 * std::abs(value))
          << name << " trial " << trial;
      all_in &= std::abs(est - value) <= 2 * se;
    }
    covered += all_in;
  }
  // ±2σ covers 95 % per parameter for a correct model; ≥ 90 % jointly is the
  // bar we set.
  EXPECT_GE(covered, 90) << model::ToString(truth.law);
  for (int trial = 0; trial < 5; ++trial) {
    const ContactLog log = Synthetic(truth, 5000 + trial, Samples(truth));
    std::vector<LawFit> fits;
    for (ContactLaw law : model::kContactLaws)
      fits.push_back(FitContactLaw(log, law, IdentifyOptions{}));
    EXPECT_EQ(ChooseContactLaw(fits).law, truth.law) << "trial " << trial;
  }
}

// The covariance of the reported parameters: symmetric, positive
// semi-definite, and its diagonal the standard errors, which the fit
// computes apart (for Hunt–Crossley's c by its own delta-method sum).
TEST(IdentifyTest, CovarianceDiagonalIsTheStandardErrors) {
  for (const Truth& truth : kTruths) {
    const LawFit fit = FitContactLaw(Synthetic(truth, 1, Samples(truth)),
                                     truth.law, IdentifyOptions{});
    const Eigen::MatrixXd& c = fit.covariance;
    ASSERT_EQ(c.rows(), static_cast<Eigen::Index>(fit.covariance_names.size()));
    ASSERT_EQ(c.rows(), fit.unknowns);
    EXPECT_LE((c - c.transpose()).norm(), 1e-12 * c.norm());
    EXPECT_GE(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(c)
                  .eigenvalues()
                  .minCoeff(),
              -1e-12 * c.norm());
    for (size_t i = 0; i < fit.covariance_names.size(); ++i) {
      const double se = fit.parameters.at(fit.covariance_names[i]).second;
      EXPECT_NEAR(std::sqrt(c(i, i)), se, 1e-9 * se)
          << model::ToString(truth.law) << " " << fit.covariance_names[i];
    }
  }
}

// Noise-free logs of one law give that law under `auto`: round-off-level
// residuals are not evidence for a more complex law.
TEST(IdentifyTest, NoiseFreeLogsGiveTheirOwnLaw) {
  for (const Truth& truth : kTruths) {
    for (double scale : {0.5, 1.0, 3.0}) {
      Truth t = truth;
      t.k *= scale;
      t.c *= scale;
      ContactLog log = Synthetic(t, 1, Samples(t));
      for (size_t i = 0; i < log.force_N.size(); ++i)
        log.force_N[i] = LawForce(t, log.depth_m[i], log.depth_rate_m_per_s[i]);
      std::vector<LawFit> fits;
      for (ContactLaw law : model::kContactLaws)
        fits.push_back(FitContactLaw(log, law, IdentifyOptions{}));
      EXPECT_EQ(ChooseContactLaw(fits).law, t.law)
          << model::ToString(t.law) << " scale " << scale;
    }
  }
}

// A log that cannot separate a damped law's parameters is `unidentifiable`,
// with no standard errors, rather than `converged` with a tiny one.
TEST(IdentifyTest, UndeterminedParametersAreUnidentifiable) {
  // A press whose depth rate is zero throughout: nothing determines c.
  ContactLog still = Synthetic(kTruths[0], 7);
  for (double& rate : still.depth_rate_m_per_s) rate = 0;
  const LawFit a = FitContactLaw(still, ContactLaw::kKelvinVoigt, {});
  EXPECT_EQ(a.status, LawFit::Status::kUnidentifiable);
  EXPECT_NE(a.message.find("does not determine c"), std::string::npos)
      << a.message;
  EXPECT_TRUE(std::isnan(a.parameters.at("k").second));
  // The same log fits the linear law: k needs no rate.
  EXPECT_EQ(FitContactLaw(still, ContactLaw::kLinear, {}).status,
            LawFit::Status::kConverged);
  // An exponential indentation, δ = δ₀ eᵗ: δ̇ = δ at every sample, so k δ and
  // c δ̇ are the same column and only k + c is determined.
  ContactLog exponential;
  exponential.source = "exponential";
  for (int i = 0; i < 1000; ++i) {
    const double t = 1e-3 * i, depth = 1e-4 * std::exp(t);
    exponential.t_s.push_back(t);
    exponential.depth_m.push_back(depth);
    exponential.depth_rate_m_per_s.push_back(depth);
    exponential.force_N.push_back(2050.0 * depth);
  }
  const LawFit b = FitContactLaw(exponential, ContactLaw::kKelvinVoigt, {});
  EXPECT_EQ(b.status, LawFit::Status::kUnidentifiable) << b.message;
  EXPECT_NE(b.message.find("apart from the other parameters"),
            std::string::npos)
      << b.message;
}

INSTANTIATE_TEST_SUITE_P(Laws, IdentifyLawTest, ::testing::ValuesIn(kTruths),
                         [](const auto& test_info) {
                           return std::string(
                               model::ToString(test_info.param.law));
                         });

}  // namespace
}  // namespace mfstudy::study
