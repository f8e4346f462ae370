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
}

// The 3-D frames' patch lies in the plane around the tool's foot point; the
// planar trace lies on the plane's line in x-y.
TEST(PlaneSurfaceTest, DisplayGeometryLiesOnThePlane) {
  const Eigen::Vector3d point(0.1, 0.2, 0.3), normal(0, 0.6, 0.8);
  const auto plane = MakePlaneSurface({point, normal});
  const Eigen::Vector3d p_W(0.5, 0.7, 0.9);
  const DisplayMesh d = plane->MakeDisplayMesh(p_W, false);
  ASSERT_EQ(d.mesh.vertices.size(), 4u);
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& v : d.mesh.vertices) {
    EXPECT_NEAR(plane->Project(v).signed_distance_m, 0.0, 1e-14);
    centre += v / 4;
  }
  EXPECT_LT((centre - plane->Project(p_W).p_WC).norm(), 1e-14);
  for (const Eigen::Vector3d& n : d.normals)
    EXPECT_NEAR(std::abs(n.dot(normal)), 1.0, 1e-14);
  const auto line =
      MakePlaneSurface({point, Eigen::Vector3d(0.6, 0.8, 0)});  // planar arm
  for (const Eigen::Vector3d& v : line->MakePlanarTrace())
    EXPECT_NEAR(line->Project(v).signed_distance_m, 0.0, 1e-14);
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
