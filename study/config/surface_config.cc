#include "study/config/surface_config.h"

namespace mfstudy::study {

std::string_view ToString(SurfaceType type) {
  switch (type) {
    case SurfaceType::kPlane:
      return "plane";
    case SurfaceType::kCylinder:
      return "cylinder";
    case SurfaceType::kMesh:
      return "mesh";
  }
  return "unknown";
}

std::shared_ptr<const surfaces::Surface> MakeSurface(const SurfaceConfig& cfg) {
  switch (cfg.type) {
    case SurfaceType::kPlane:
      return surfaces::MakePlaneSurface(cfg.plane);
    case SurfaceType::kCylinder:
      return surfaces::MakeCylinderSurface(cfg.cylinder);
    case SurfaceType::kMesh:
      if (!cfg.mesh)
        throw std::invalid_argument(cfg.mesh_path + ": mesh not loaded");
      return surfaces::MakeMeshSurface(*cfg.mesh, cfg.mesh_path,
                                       cfg.require_closed);
  }
  throw std::invalid_argument("unknown surface type");
}

}  // namespace mfstudy::study
