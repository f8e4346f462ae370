// libFuzzer target: the URDF loader (urdfdom, then our checks of the chain and
// its physics) on arbitrary file contents, with the tool link "tool". Any
// outcome but a model or std::invalid_argument is a finding.
#include <unistd.h>

#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>

#include "model/robot_model.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path =
      "/tmp/mfstudy_urdf_fuzz." + std::to_string(getpid()) + ".urdf";
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(data), size);
  try {
    mfstudy::model::RobotModel::LoadUrdf(path, "tool",
                                         mfstudy::model::TaskSpace::kXYZ);
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
