// libFuzzer target: the mesh loader (CGAL's OFF reader, then our checks and
// the AABB tree) on arbitrary file contents, and a query when a surface is
// built. Any outcome but a surface or std::invalid_argument is a finding.
#include <unistd.h>

#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>

#include "surfaces/surface.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path =
      "/tmp/mfstudy_mesh_fuzz." + std::to_string(getpid()) + ".off";
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(data), size);
  try {
    const auto surface = mfstudy::surfaces::LoadMeshSurface(path);
    surface->Project(Eigen::Vector3d(0.1, 0.2, 0.3));
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
