// The engines behind PlantSimulation, and the factory that picks one.
#include <memory>
#include <stdexcept>
#include <string>

#include "model/plant.h"
#ifdef MFSTUDY_HAVE_MUJOCO
#include "model/mujoco_plant.h"
#endif

namespace mfstudy::model {
namespace {

// A Simbody simulation with the Plant it runs on.
class SimbodySimulation : public PlantSimulation {
 public:
  SimbodySimulation(const RobotModel& robot,
                    std::shared_ptr<const surfaces::Surface> surface,
                    const PlantOptions& options, const Eigen::VectorXd& q0)
      : plant_(robot, std::move(surface), options), run_(plant_, q0) {}

  PlantSample Sample() const override { return run_.Sample(); }
  void SetCommand(const Eigen::VectorXd& omega) override {
    run_.SetCommand(omega);
  }
  void AdvanceTo(double t_s) override { run_.AdvanceTo(t_s); }

 private:
  const Plant plant_;
  PlantRun run_;
};

}  // namespace

std::string_view ToString(Engine engine) {
  switch (engine) {
    case Engine::kSimbody:
      return "simbody";
    case Engine::kMujoco:
      return "mujoco";
  }
  return "unknown";
}

std::optional<Engine> ParseEngine(std::string_view name) {
  for (Engine e : kEngines)
    if (name == ToString(e)) return e;
  return std::nullopt;
}

bool IsAvailable(Engine engine) {
  switch (engine) {
    case Engine::kSimbody:
      return true;
    case Engine::kMujoco:
#ifdef MFSTUDY_HAVE_MUJOCO
      return true;
#else
      return false;
#endif
  }
  return false;
}

std::string_view ToString(MujocoContact contact) {
  switch (contact) {
    case MujocoContact::kLaw:
      return "law";
    case MujocoContact::kNative:
      return "native";
  }
  return "unknown";
}

std::unique_ptr<PlantSimulation> StartPlant(
    const RobotModel& robot, std::shared_ptr<const surfaces::Surface> surface,
    const PlantOptions& options, const Eigen::VectorXd& q0) {
  switch (options.engine) {
    case Engine::kSimbody:
      return std::make_unique<SimbodySimulation>(robot, std::move(surface),
                                                 options, q0);
    case Engine::kMujoco:
#ifdef MFSTUDY_HAVE_MUJOCO
      return StartMujocoPlant(robot, std::move(surface), options, q0);
#else
      break;
#endif
  }
  throw std::invalid_argument("StartPlant: this build has no engine " +
                              std::string(ToString(options.engine)));
}

}  // namespace mfstudy::model
