#pragma once

// The surfaces a study can use, in one place: the study key `surface.type`,
// the block's keys and the factory (surface_config.cc). Adding a surface is a
// new surfaces/<name>_surface.cc behind surfaces::Surface plus its cases here
// (docs/architecture.md); -Wswitch names every switch that must handle it.

#include <array>
#include <map>
#include <memory>
#include <string>
#include <string_view>

#include "surfaces/surface.h"

namespace mfstudy::study {

enum class SurfaceType { kPlane, kCylinder, kSphere, kMesh };
/// Every type, as the study key `surface.type` spells them.
inline constexpr std::array<SurfaceType, 4> kSurfaceTypes = {
    SurfaceType::kPlane, SurfaceType::kCylinder, SurfaceType::kSphere,
    SurfaceType::kMesh};
std::string_view ToString(SurfaceType type);

struct SurfaceConfig {
  SurfaceType type{SurfaceType::kPlane};
  surfaces::PlaneSpec plane;
  surfaces::CylinderSpec cylinder;
  surfaces::SphereSpec sphere;
  /// Mesh: the file, resolved against the study file's folder, and its
  /// triangles, read once per study.
  std::string mesh_path;
  std::shared_ptr<const surfaces::TriangleMesh> mesh;
  bool require_closed{false};
};

namespace internal {
class Reader;
}

/// Meshes read and checked so far, by file (and closedness rule), so that a
/// study reads each once.
using MeshCache =
    std::map<std::string, std::shared_ptr<const surfaces::TriangleMesh>>;

/// Reads a `surface` block: its type's keys, and a mesh's file (once per
/// study, through `meshes`), checked by building the surface once.
/// @throws ConfigError naming the file, the key, the value and the rule.
void ReadSurfaceConfig(internal::Reader r, MeshCache* meshes,
                       SurfaceConfig* config);

/// The surface of a run (each run builds its own: a mesh's AABB tree is not
/// shared between threads). @throws std::invalid_argument on a bad spec.
std::shared_ptr<const surfaces::Surface> MakeSurface(
    const SurfaceConfig& config);

}  // namespace mfstudy::study
