#include "study/config/surface_config.h"

#include <filesystem>

#include "study/config/json_reader.h"

namespace mfstudy::study {

namespace fs = std::filesystem;

std::string_view ToString(SurfaceType type) {
  switch (type) {
    case SurfaceType::kPlane:
      return "plane";
    case SurfaceType::kCylinder:
      return "cylinder";
    case SurfaceType::kSphere:
      return "sphere";
    case SurfaceType::kMesh:
      return "mesh";
  }
  return "unknown";
}

// Each surface type's keys (docs/surfaces.md).
void ReadSurfaceConfig(internal::Reader r, MeshCache* meshes,
                       SurfaceConfig* cfg) {
  // No arm study has geometry beyond 1e3 m (and the projections would lose
  // every digit of the tool's position to it).
  auto within = [&r](const char* key, const Eigen::VectorXd& v) {
    if (!(v.cwiseAbs().maxCoeff() <= 1e3))
      r.Fail(key, "must be at most 1e3 m in magnitude");
  };
  cfg->type = r.Enum<SurfaceType>("type", std::nullopt, kSurfaceTypes);
  switch (cfg->type) {
    case SurfaceType::kMesh: {
      cfg->mesh_path = r.FilePath("path");
      cfg->require_closed = r.Bool("require_closed", cfg->require_closed);
      if (!fs::exists(cfg->mesh_path))
        r.Fail("path", "file not found: " + cfg->mesh_path);
      if (fs::is_directory(cfg->mesh_path))
        r.Fail("path", "is a folder, not a mesh file: " + cfg->mesh_path);
      // Read and checked once per file and closedness rule, not once per run.
      std::shared_ptr<const surfaces::TriangleMesh>& mesh =
          (*meshes)[cfg->mesh_path + (cfg->require_closed ? "\n(closed)" : "")];
      try {
        if (!mesh) {
          cfg->mesh = std::make_shared<const surfaces::TriangleMesh>(
              surfaces::LoadTriangleMesh(cfg->mesh_path));
          MakeSurface(*cfg);  // the mesh's rules, checked before anything runs
          mesh = cfg->mesh;
        }
        cfg->mesh = mesh;
      } catch (const std::invalid_argument& e) {
        r.Fail("path", e.what());
      }
      break;
    }
    case SurfaceType::kPlane:
      cfg->plane.point_W = r.Vector("point", 3, Eigen::Vector3d::Zero());
      within("point", cfg->plane.point_W);
      cfg->plane.normal_W = r.Vector("normal", 3);
      if (surfaces::CalcUnitVector(cfg->plane.normal_W).isZero())
        r.Fail("normal", "must be a non-zero vector");
      break;
    case SurfaceType::kCylinder:
      cfg->cylinder.center_W = r.Vector("center", 3);
      cfg->cylinder.axis_W = r.Vector("axis", 3, cfg->cylinder.axis_W);
      if (surfaces::CalcUnitVector(cfg->cylinder.axis_W).isZero())
        r.Fail("axis", "must be a non-zero vector");
      cfg->cylinder.radius_m = r.Positive("radius_m");
      within("center", cfg->cylinder.center_W);
      within("radius_m", Eigen::VectorXd::Constant(1, cfg->cylinder.radius_m));
      break;
    case SurfaceType::kSphere:
      cfg->sphere.center_W = r.Vector("center", 3);
      cfg->sphere.radius_m = r.Positive("radius_m");
      within("center", cfg->sphere.center_W);
      within("radius_m", Eigen::VectorXd::Constant(1, cfg->sphere.radius_m));
      break;
  }
  r.Finish();
}

std::shared_ptr<const surfaces::Surface> MakeSurface(const SurfaceConfig& cfg) {
  switch (cfg.type) {
    case SurfaceType::kPlane:
      return surfaces::MakePlaneSurface(cfg.plane);
    case SurfaceType::kCylinder:
      return surfaces::MakeCylinderSurface(cfg.cylinder);
    case SurfaceType::kSphere:
      return surfaces::MakeSphereSurface(cfg.sphere);
    case SurfaceType::kMesh:
      if (!cfg.mesh)
        throw std::invalid_argument(cfg.mesh_path + ": mesh not loaded");
      return surfaces::MakeMeshSurface(*cfg.mesh, cfg.mesh_path,
                                       cfg.require_closed);
  }
  throw std::invalid_argument("unknown surface type");
}

}  // namespace mfstudy::study
