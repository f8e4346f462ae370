#include "study/run/link_clearance.h"

#include <algorithm>
#include <vector>

namespace mfstudy::study {

Eigen::VectorXd CalcLinkDepths(const model::RobotModel& robot,
                               const Eigen::VectorXd& q,
                               const model::ChainPose& pose,
                               const surfaces::Surface& surface,
                               double link_radius_m) {
  const std::vector<model::LinkCapsule>& capsules = robot.link_capsules();
  // URDF shapes need the bodies' frames; the default segments run between
  // joint origins, which the chain pose has.
  std::vector<Eigen::Isometry3d> X_WB;
  Eigen::VectorXd out = Eigen::VectorXd::Zero(capsules.size());
  for (size_t i = 0; i < capsules.size(); ++i) {
    const model::LinkCapsule& c = capsules[i];
    Eigen::Vector3d a, b;
    double radius = link_radius_m;
    if (c.from_urdf) {
      if (X_WB.empty()) X_WB = model::CalcBodyPoses(robot, q);
      a = X_WB[c.body] * c.a_B;
      b = X_WB[c.body] * c.b_B;
      radius = c.radius_m;
    } else {
      a = pose.p_WJ[c.body];
      b = pose.p_WJ[c.body + 1];
    }
    out[i] = std::max(0.0, surfaces::CalcCapsuleDepth(surface, a, b, radius));
  }
  return out;
}

}  // namespace mfstudy::study
