// Tests for the sphere of surfaces/surface.h against its closed form, and its
// display geometry lying on it.
#include <gtest/gtest.h>

#include <random>

#include "surfaces/surface.h"

namespace mfstudy::surfaces {
namespace {

TEST(SphereSurfaceTest, ProjectsOntoTheSphere) {
  const Eigen::Vector3d c(0.5, 0.0, 0.2);
  const auto sphere = MakeSphereSurface({c, 0.3});
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d q(u(rng), u(rng), u(rng));
    const SurfaceProjection p = sphere->Project(q);
    EXPECT_NEAR(p.signed_distance_m, (q - c).norm() - 0.3, 1e-15);
    EXPECT_NEAR((p.p_WC - c).norm(), 0.3, 1e-15);
    EXPECT_NEAR(p.n_W.norm(), 1.0, 1e-15);
    // The closest point is on the ray from the centre through q.
    EXPECT_LT((p.n_W - (q - c).normalized()).norm(), 1e-14);
  }
  EXPECT_THROW(MakeSphereSurface({c, 0.0}), std::invalid_argument);
}

TEST(SphereSurfaceTest, DisplayGeometryLiesOnTheSphere) {
  const auto sphere = MakeSphereSurface({Eigen::Vector3d(0.5, 0, 0.1), 0.3});
  const DisplayMesh d = sphere->MakeDisplayMesh(
      Eigen::AlignedBox3d(Eigen::Vector3d::Zero()), false);
  ASSERT_EQ(d.normals.size(), d.mesh.vertices.size());
  for (const Eigen::Vector3d& v : d.mesh.vertices)
    EXPECT_NEAR(sphere->Project(v).signed_distance_m, 0.0, 1e-15);
  const std::vector<Eigen::Vector3d> trace = sphere->MakePlanarTrace();
  ASSERT_FALSE(trace.empty());
  for (const Eigen::Vector3d& p : trace)
    EXPECT_NEAR(sphere->Project(p).signed_distance_m, 0.0, 1e-15);
}

}  // namespace
}  // namespace mfstudy::surfaces
