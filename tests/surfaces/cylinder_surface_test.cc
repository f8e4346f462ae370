// Tests for the cylinder of surfaces/surface.h against its closed form.
#include <gtest/gtest.h>

#include "surfaces/surface.h"

namespace mfstudy::surfaces {
namespace {

TEST(CylinderSurfaceTest, DistanceNormalAndCurvature) {
  const auto cyl = MakeCylinderSurface(
      {Eigen::Vector3d(0.3, 0.3, 0), Eigen::Vector3d(0, 0, 2), 0.2});
  // The paper's arc: the bottom point (0.3, 0.1) and a point 5 cm below it.
  const SurfaceProjection p = cyl->Project(Eigen::Vector3d(0.3, 0.05, 0.7));
  EXPECT_NEAR(p.signed_distance_m, 0.05, 1e-15);
  EXPECT_LT((p.n_W - Eigen::Vector3d(0, -1, 0)).norm(), 1e-15);
  EXPECT_LT((p.p_WC - Eigen::Vector3d(0.3, 0.1, 0.7)).norm(), 1e-15);
  const SurfaceProjection inside = cyl->Project(Eigen::Vector3d(
      0.3 + 0.15 * std::cos(1.0), 0.3 + 0.15 * std::sin(1.0), 0));
  EXPECT_NEAR(inside.signed_distance_m, -0.05, 1e-15);
  EXPECT_NEAR(inside.n_W.dot(Eigen::Vector3d(std::cos(1.0), std::sin(1.0), 0)),
              1.0, 1e-15);
  EXPECT_DOUBLE_EQ(cyl->FindCurvature(Eigen::Vector3d::Zero()),
                   0.5 / 0.2);  // mean curvature 1/(2R)
}

TEST(CylinderSurfaceTest, RejectsBadSpecs) {
  EXPECT_THROW(MakeCylinderSurface(
                   {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.2}),
               std::invalid_argument);
  EXPECT_THROW(MakeCylinderSurface(
                   {Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), -1}),
               std::invalid_argument);
}

}  // namespace
}  // namespace mfstudy::surfaces
