#pragma once

// The surfaces a study can use, in one place: the study key `surface.type`,
// the block's keys (surface_config.cc) and the factory. Adding a surface is a
// new surfaces/<name>_surface.cc behind surfaces::Surface plus its case here
// (docs/architecture.md); -Wswitch names every switch that must handle it.

#include <memory>
#include <string>
#include <string_view>

#include "surfaces/surface.h"

namespace mfstudy::study {

enum class SurfaceType { kPlane, kCylinder, kMesh };
std::string_view ToString(SurfaceType type);

struct SurfaceConfig {
  SurfaceType type{SurfaceType::kPlane};
  surfaces::PlaneSpec plane;
  surfaces::CylinderSpec cylinder;
  /// Mesh: the file, resolved against the study file's folder, and its
  /// triangles, read once per study.
  std::string mesh_path;
  std::shared_ptr<const surfaces::TriangleMesh> mesh;
  bool require_closed{false};
};

/// The surface of a run (each run builds its own: a mesh's AABB tree is not
/// shared between threads). @throws std::invalid_argument on a bad spec.
std::shared_ptr<const surfaces::Surface> MakeSurface(
    const SurfaceConfig& config);

}  // namespace mfstudy::study
