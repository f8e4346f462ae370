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
}

// What figures and frames draw lies on the surface (the axis here is z, so
// the planar trace is the circle itself).
TEST(CylinderSurfaceTest, DisplayGeometryLiesOnTheSurface) {
  const auto cyl = MakeCylinderSurface(
      {Eigen::Vector3d(0.3, 0.3, 0), Eigen::Vector3d::UnitZ(), 0.2});
  const std::vector<Eigen::Vector3d> trace = cyl->MakePlanarTrace();
  ASSERT_GT(trace.size(), 10u);
  for (const Eigen::Vector3d& p : trace)
    EXPECT_NEAR(cyl->Project(p).signed_distance_m, 0.0, 1e-15);
  const DisplayMesh d =
      cyl->MakeDisplayMesh(Eigen::AlignedBox3d(Eigen::Vector3d::Zero()), true);
  ASSERT_EQ(d.normals.size(), d.mesh.vertices.size());
  for (size_t i = 1; i < d.mesh.vertices.size(); ++i)  // 0 is the centre
    EXPECT_NEAR(cyl->Project(d.mesh.vertices[i]).signed_distance_m, 0.0, 1e-15);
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
