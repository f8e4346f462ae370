// Tests for the mesh surface of surfaces/surface.h: tessellated plane, sphere
// and cylinder against their closed forms within the tessellation's sagitta
// bound, and every mesh error.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

#include "surfaces/mesh_generators.h"
#include "surfaces/surface.h"
#include "tests/surfaces/closed_meshes.h"
#include "tests/test_utilities.h"

namespace mfstudy::surfaces {
namespace {

TEST(MeshSurfaceTest, TessellatedPlaneIsExact) {
  const auto mesh =
      MakeMeshSurface(MakeHeightFieldPlate({-1, -1}, {2, 2}, 10, 10,
                                           [](double, double) { return 0.25; }),
                      "plate");
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-0.9, 0.9);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d q(u(rng), u(rng), u(rng));
    const SurfaceProjection p = mesh->Project(q);
    EXPECT_NEAR(p.signed_distance_m, q.z() - 0.25, 1e-12);
    EXPECT_LT((p.n_W - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  }
}

// A UV sphere with angular step Δ = π/n_lat (= 2π/n_lon here) lies within
// R(1 − cos Δ) of the sphere (the sagitta of a chord spanning two steps, a
// bound for a triangle's interior); its interpolated normals within Δ.
TEST(MeshSurfaceTest, SphereWithinSagittaBound) {
  const double R = 0.1;
  const int n_lat = 40, n_lon = 80;
  const double delta = M_PI / n_lat, sagitta = R * (1 - std::cos(delta));
  const auto mesh = MakeMeshSurface(
      MakeUvSphere(Eigen::Vector3d(0.3, 0, 0.1), R, n_lat, n_lon), "sphere",
      /*require_closed=*/true);
  std::mt19937 rng(2);
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> r(0.5 * R, 1.5 * R);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d dir =
        Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    const double rho = r(rng);
    const Eigen::Vector3d q = Eigen::Vector3d(0.3, 0, 0.1) + rho * dir;
    const SurfaceProjection p = mesh->Project(q);
    EXPECT_NEAR(p.signed_distance_m, rho - R, sagitta) << i;
    EXPECT_LT(std::acos(std::min(1.0, p.n_W.dot(dir))), delta) << i;
    EXPECT_NEAR(p.n_W.norm(), 1.0, 1e-12);
  }
}

TEST(MeshSurfaceTest, CylinderWithinSagittaBound) {
  const double R = 0.2;
  const int n = 128;
  const double sagitta = R * (1 - std::cos(M_PI / n));
  const auto mesh = MakeMeshSurface(MakeClosedCylinder({0.3, 0.3}, R, -1, 1, n),
                                    "cylinder", true);
  const auto exact = MakeCylinderSurface(
      {Eigen::Vector3d(0.3, 0.3, 0), Eigen::Vector3d::UnitZ(), R});
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ang(0, 2 * M_PI), rad(0.15, 0.25),
      z(-0.5, 0.5);
  for (int i = 0; i < 500; ++i) {
    const double a = ang(rng), rho = rad(rng);
    const Eigen::Vector3d q(0.3 + rho * std::cos(a), 0.3 + rho * std::sin(a),
                            z(rng));
    EXPECT_NEAR(mesh->Project(q).signed_distance_m,
                exact->Project(q).signed_distance_m, sagitta);
  }
}

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

void ExpectError(const std::function<void()>& f, const std::string& part) {
  EXPECT_TRUE(testing::ThrowsContaining<std::invalid_argument>(f, {part}));
}

// A plate z = h(x, y) with its faces up is a height map over its rectangle;
// a closed mesh, a plate turned over, one with a face flipped, and two
// plates stacked are not.
TEST(MeshSurfaceTest, HeightMapsAreFound) {
  const auto ramp = [](double x, double y) { return 0.1 * x - 0.05 * y; };
  const TriangleMesh plate = MakeHeightFieldPlate({-1, 0}, {2, 1}, 8, 4, ramp);
  const std::optional<SurfacePrimitive> map = FindHeightMap(plate);
  ASSERT_TRUE(map);
  EXPECT_EQ(map->kind, SurfacePrimitive::Kind::kHeightMap);
  EXPECT_LT((map->point_W - Eigen::Vector3d(-1, 0, -0.15)).norm(), 1e-12);
  EXPECT_LT((map->axis_W - Eigen::Vector3d(1, 1, 0.1)).norm(), 1e-12);
  EXPECT_EQ(MakeMeshSurface(plate, "plate")->GetPrimitive()->kind,
            SurfacePrimitive::Kind::kHeightMap);
  EXPECT_FALSE(FindHeightMap(MakeClosedCylinder({0.3, 0.3}, 0.2, -1, 1, 16)));
  TriangleMesh flipped = plate;
  std::swap(flipped.faces[3][0], flipped.faces[3][1]);
  EXPECT_FALSE(FindHeightMap(flipped));
  TriangleMesh turned = plate;
  for (auto& f : turned.faces) std::swap(f[0], f[1]);
  EXPECT_FALSE(FindHeightMap(turned));
  TriangleMesh stacked = plate;
  const int n = static_cast<int>(plate.vertices.size());
  for (const Eigen::Vector3d& v : plate.vertices)
    stacked.vertices.push_back(v + Eigen::Vector3d(0, 0, 0.5));
  for (const auto& f : plate.faces)
    stacked.faces.push_back({f[0] + n, f[1] + n, f[2] + n});
  EXPECT_FALSE(FindHeightMap(stacked));
}

TEST(MeshSurfaceTest, Errors) {
  ExpectError([] { MakeMeshSurface(TriangleMesh{}, "empty.off"); }, "empty");
  TriangleMesh fin;  // three triangles on one edge
  fin.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  fin.faces = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  ExpectError([&] { MakeMeshSurface(fin, "fin.off"); }, "not a manifold");
  ExpectError(
      [] {
        MakeMeshSurface(
            MakeHeightFieldPlate({0, 0}, {1, 1}, 2, 2,
                                 [](double, double) { return 0.0; }),
            "plate.off", true);
      },
      "open");
  ExpectError([] { LoadMeshSurface("/nonexistent/mesh.off"); }, "cannot open");
  TriangleMesh far = fin;  // beyond 1e3 m CGAL's exact fallback overflows
  far.faces = {{0, 1, 2}};
  far.vertices[1].x() = 1e200;
  ExpectError([&] { MakeMeshSurface(far, "far.off"); }, "beyond 1e3 m");
  const std::string quad = WriteTemp(
      "quad.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
  ExpectError([&] { LoadMeshSurface(quad); }, "triangles");
  const std::string junk = WriteTemp("junk.off", "this is not a mesh\n");
  ExpectError([&] { LoadMeshSurface(junk); }, "not a readable");
  // A negative per-face count made CGAL's OFF reader resize beyond max_size
  // (found by tests/fuzz/mesh_fuzz.cc); a huge one asks for gigabytes.
  const std::string negative = WriteTemp(
      "negative.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n-4 0 1 2\n");
  ExpectError([&] { LoadMeshSurface(negative); }, "triangles");
  const std::string long_face = WriteTemp(
      "long_face.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2000000000 0 1 2\n");
  ExpectError([&] { LoadMeshSurface(long_face); }, "triangles");
  // Counts in the header are bounded by the file's size before anything is
  // allocated (CGAL would reserve 24 GB for this 25-byte file).
  const std::string huge =
      WriteTemp("huge.off", "OFF\n1000000000 1 0\n0 0 0\n");
  ExpectError([&] { LoadMeshSurface(huge); },
              "no larger than the file (25 bytes)");
  // CGAL doubles the edge count in an int before checking it, and reads a
  // binary header unchecked (found by tests/fuzz/mesh_fuzz.cc under UBSan).
  const std::string edges = WriteTemp(
      "edges.off", "OFF\n3 1 -1340208592\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  ExpectError([&] { LoadMeshSurface(edges); }, "non-negative integers");
  const std::string binary = WriteTemp(
      "binary.off", std::string("OFF\nBINARY#\n\x01\x02\xb0\x1e", 16));
  ExpectError([&] { LoadMeshSurface(binary); }, "binary OFF is not supported");
  // CGAL reads "OFF" glued to a byte as its keyword, and then the binary
  // header behind it (mesh_fuzz again).
  const std::string glued = WriteTemp(
      "glued.off", std::string("OFF\x8d\nBINARY#\n\x01\x02\xb0\x1e", 17));
  ExpectError([&] { LoadMeshSurface(glued); }, "the first word must be OFF");
  // Its texture variant's scanner reads outside its arrays: refused too.
  const std::string textured =
      WriteTemp("textured.off",
                "STOFF\n3 1 0\n0 0 0 0 0\n1 0 0 1 0\n0 1 0 0 1\n3 0 1 2\n");
  ExpectError([&] { LoadMeshSurface(textured); }, "only plain ASCII OFF");
  const std::string commented = WriteTemp(
      "commented.off",
      "OFF # a comment\n# another\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(LoadTriangleMesh(commented).faces.size(), 1u);
  const std::string wide_list = WriteTemp(
      "wide.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list int int vertex_indices\nend_header\n0 0 0\n1 0 0\n"
      "0 1 0\n2000000000 0 1 2\n");
  ExpectError([&] { LoadMeshSurface(wide_list); }, "wider than 8 bits");
  const std::string ply = WriteTemp(
      "triangle.ply",
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n"
      "property float y\nproperty float z\nelement face 4\n"
      "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n"
      "0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  EXPECT_EQ(LoadTriangleMesh(ply).faces.size(), 4u);
}

TEST(MeshSurfaceTest, OffRoundTrip) {
  const TriangleMesh m = MakeUvSphere(Eigen::Vector3d::Zero(), 0.1, 8, 16);
  const std::string path = ::testing::TempDir() + "sphere.off";
  WriteMeshOff(m, path);
  const auto loaded = LoadMeshSurface(path, true);
  EXPECT_LT(loaded->Project(Eigen::Vector3d::Zero()).signed_distance_m,
            0);  // the centre is inside
  EXPECT_GT(loaded->Project(Eigen::Vector3d(0.2, 0, 0)).signed_distance_m, 0);
}

}  // namespace
}  // namespace mfstudy::surfaces
