// Tests for surfaces/surface.h's CalcCapsuleDepth against closed forms: a
// capsule against a plane (deepest at an end) and against a sphere (deepest
// at the segment point closest to the centre).
#include "surfaces/surface.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace mfstudy::surfaces {
namespace {

TEST(CapsuleDepthTest, AgainstAPlaneTheDeeperEndDecides) {
  const auto plane = MakePlaneSurface({Eigen::Vector3d(0, 0, 0.1),
                                       Eigen::Vector3d::UnitZ()});
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Vector3d a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    const double r = 0.05 * (u(rng) + 0.5);
    const double expected = r - (std::min(a.z(), b.z()) - 0.1);
    const double got = CalcCapsuleDepth(*plane, a, b, r);
    if (expected > 0)
      EXPECT_NEAR(got, expected, 1e-12) << trial;
    else
      EXPECT_LE(got, 0.0) << trial;
  }
}

// The sphere's material is inside: depth = r + R − dist(centre, segment),
// the deepest point in the middle of the segment, not at an end.
TEST(CapsuleDepthTest, AgainstASphereTheClosestPointDecides) {
  const Eigen::Vector3d c(0.2, -0.1, 0.3);
  const double R = 0.15;
  const auto sphere = MakeSphereSurface({c, R});
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  int deep = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d a = c + Eigen::Vector3d(u(rng), u(rng), u(rng));
    const Eigen::Vector3d b = c + Eigen::Vector3d(u(rng), u(rng), u(rng));
    const double r = 0.02;
    const double s =
        std::clamp((c - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    const double dist = (a + s * (b - a) - c).norm();
    const double expected = r + R - dist;
    const double got = CalcCapsuleDepth(*sphere, a, b, r, 1e-6, 10000);
    if (expected > 0) {
      EXPECT_NEAR(got, expected, 1e-6) << trial;
      deep += s > 0 && s < 1;
    } else {
      EXPECT_LE(got, 1e-6) << trial;
    }
  }
  EXPECT_GT(deep, 20);  // the interior case was exercised
}

}  // namespace
}  // namespace mfstudy::surfaces
