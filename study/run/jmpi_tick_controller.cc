#include "control/jmpi_controller.h"
#include "study/run/tick_controller.h"

namespace mfstudy::study {
namespace {

class JmpiTickController final : public TickController {
 public:
  explicit JmpiTickController(const control::JmpiParams& params)
      : params_(params) {}

  TickControl Step(const control::VelocityQp& qp, double) override {
    const control::JmpiResult j = control::CalcJmpiCommand(qp, params_);
    TickControl out;
    out.damping = j.damping;
    if (j.omega.allFinite()) {
      out.omega = j.omega;
      out.status = control::SolveStatus::kDirect;
    } else {
      out.omega = Eigen::VectorXd::Zero(qp.num_dofs());
      out.status = control::SolveStatus::kNonFinite;
    }
    return out;
  }
  // JMPI has no inequality handling: nothing to certify.
  bool certifiable() const override { return false; }
  std::string name() const override { return "jmpi"; }

 private:
  control::JmpiParams params_;
};

}  // namespace

std::unique_ptr<TickController> MakeJmpiTickController(
    const ControllerConfig& c) {
  return std::make_unique<JmpiTickController>(c.jmpi);
}

}  // namespace mfstudy::study
