// Tests for surfaces/surface.h (the plane, against its closed form).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "surfaces/surface.h"

namespace mfstudy::surfaces {
namespace {

TEST(PlaneSurfaceTest, ProjectionMatchesClosedForm) {
  const Eigen::Vector3d point(0.1, -0.2, 0.3);
  const Eigen::Vector3d normal = Eigen::Vector3d(1, 2, 2) / 3.0;
  const auto plane =
      MakePlaneSurface({point, 3.0 * normal});  // any length: normalised
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d q(u(rng), u(rng), u(rng));
    const double d = normal.dot(q - point);
    const SurfaceProjection proj = plane->Project(q);
    // Double-precision construction: a few ulps of metre-sized numbers.
    EXPECT_NEAR(proj.signed_distance_m, d, 1e-14);
    EXPECT_LT((proj.p_WC - (q - d * normal)).norm(), 1e-14);
    EXPECT_LT((proj.n_W - normal).norm(), 1e-15);
  }
  EXPECT_EQ(plane->FindCurvature(point), 0.0);
  EXPECT_EQ(plane->kind(), "plane");
}

TEST(PlaneSurfaceTest, ToolFrameIsRightHandedWithNormalLast) {
  const auto plane =
      MakePlaneSurface({Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 1, 0)});
  const Eigen::Matrix3d S = plane->CalcToolFrame(Eigen::Vector3d(0.3, 0.1, 0));
  EXPECT_LT((S * S.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-15);
  EXPECT_NEAR(S.determinant(), 1.0, 1e-15);
  EXPECT_LT((S.row(2).transpose() - Eigen::Vector3d(0, 1, 0)).norm(), 1e-15);
  EXPECT_LT((S.row(0).transpose() - Eigen::Vector3d(1, 0, 0)).norm(), 1e-15);
  // A hint along the normal still yields a tangent frame.
  const Eigen::Matrix3d S2 =
      plane->CalcToolFrame(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY());
  EXPECT_NEAR(std::abs(S2.row(0).dot(Eigen::RowVector3d(0, 1, 0))), 0.0, 1e-15);
}

TEST(PlaneSurfaceTest, RejectsZeroNormal) {
  EXPECT_THROW(
      MakePlaneSurface({Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}),
      std::invalid_argument);
}

}  // namespace
}  // namespace mfstudy::surfaces
