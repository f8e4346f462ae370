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

// The 3-D frames' patch lies in the plane and covers the footprint of the
// region the arm moves in (every corner's foot inside it), with a margin of
// at most 15 % and 2 cm on each side; the planar trace lies on the plane's
// line in x-y.
TEST(PlaneSurfaceTest, DisplayGeometryLiesOnThePlane) {
  const Eigen::Vector3d point(0.1, 0.2, 0.3), normal(0, 0.6, 0.8);
  const auto plane = MakePlaneSurface({point, normal});
  const Eigen::AlignedBox3d region(Eigen::Vector3d(-0.2, 0.3, 0.4),
                                   Eigen::Vector3d(0.5, 0.7, 1.2));
  const DisplayMesh d = plane->MakeDisplayMesh(region, false);
  ASSERT_EQ(d.mesh.vertices.size(), 4u);
  for (const Eigen::Vector3d& v : d.mesh.vertices)
    EXPECT_NEAR(plane->Project(v).signed_distance_m, 0.0, 1e-14);
  for (const Eigen::Vector3d& n : d.normals)
    EXPECT_NEAR(std::abs(n.dot(normal)), 1.0, 1e-14);
  // The quad's edges e1 = v1 − v0, e2 = v3 − v0: a foot f is inside iff its
  // coordinates along them are in [0, 1].
  const Eigen::Vector3d v0 = d.mesh.vertices[0], e1 = d.mesh.vertices[1] - v0,
                        e2 = d.mesh.vertices[3] - v0;
  ASSERT_NEAR(e1.dot(e2), 0.0, 1e-12);
  double lo1 = 1, hi1 = 0, lo2 = 1, hi2 = 0;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d foot =
        plane
            ->Project(
                region.corner(static_cast<Eigen::AlignedBox3d::CornerType>(k)))
            .p_WC;
    const double a = (foot - v0).dot(e1) / e1.squaredNorm(),
                 b = (foot - v0).dot(e2) / e2.squaredNorm();
    lo1 = std::min(lo1, a), hi1 = std::max(hi1, a);
    lo2 = std::min(lo2, b), hi2 = std::max(hi2, b);
  }
  EXPECT_GT(lo1, 0);
  EXPECT_LT(hi1, 1);
  EXPECT_GT(lo2, 0);
  EXPECT_LT(hi2, 1);
  // The footprint's share of each edge: 1 / (1.3 + 0.04 / spread) or more.
  EXPECT_GT(hi1 - lo1, 0.6);
  EXPECT_GT(hi2 - lo2, 0.6);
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
