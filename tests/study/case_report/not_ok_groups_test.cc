// Tests for study/case_report/not_ok_groups.h on hand-made runs: each run
// not ok is in exactly one group (that of its first reason), the worst
// amount is the group's largest, and a joint position past its bound within
// the encoders' error alone is a group of its own.
#include "study/case_report/not_ok_groups.h"

#include <gtest/gtest.h>

#include <limits>
#include <nlohmann/json.hpp>

namespace mfstudy::study {
namespace {

using nlohmann::json;

RunResult NotOkRun(RunStatus status, const std::vector<ReasonTag>& tags) {
  RunResult r;
  r.status = status;
  r.reason_kinds = tags;
  r.reasons.resize(tags.size(), "why");
  return r;
}

TEST(NotOkGroupsTest, EachRunInTheGroupOfItsFirstReason) {
  RunConfig cfg;
  cfg.case_name = "c";
  cfg.bounds.q_min = Eigen::VectorXd::Constant(1, -1.0);
  cfg.bounds.q_max = Eigen::VectorXd::Constant(1, 1.0);
  cfg.sensors.encoder_noise_rad = 1e-4;  // 4 sigma: 4e-4 rad
  std::vector<RunConfig> configs(6, cfg);
  const char* names[] = {"ok",     "failed", "infeasible",
                         "lost_a", "lost_b", "encoder"};
  for (size_t i = 0; i < 6; ++i) configs[i].run_name = names[i];
  const double none = std::numeric_limits<double>::quiet_NaN();
  std::vector<RunResult> runs = {
      NotOkRun(RunStatus::kOk, {}),
      NotOkRun(RunStatus::kFailed, {{ReasonKind::kFailed, none, ""}}),
      // Its later reason does not count twice.
      NotOkRun(RunStatus::kDegraded,
               {{ReasonKind::kLostContact, 9.0, "s"},
                {ReasonKind::kInfeasibleTicks, 5, "ticks"}}),
      NotOkRun(RunStatus::kDegraded, {{ReasonKind::kLostContact, 0.2, "s"}}),
      NotOkRun(RunStatus::kDegraded,
               {{ReasonKind::kLostContact, 0.5, "s"},
                {ReasonKind::kJointVelocity, 3, "rad/s"}}),
      NotOkRun(RunStatus::kDegraded,
               {{ReasonKind::kJointPosition, 1e-4, "rad"}})};
  RunResult& encoder = runs[5];
  encoder.metrics.violations.joint_position = 2;
  encoder.limit_events = {
      {1, JointBound::kQMax, LimitEventKind::kExceeded, 0.0, 0.0, 1.0001}};
  std::vector<const RunConfig*> c;
  std::vector<const RunResult*> r;
  for (size_t i = 0; i < 6; ++i) {
    c.push_back(&configs[i]);
    r.push_back(&runs[i]);
  }
  const json groups = GroupNotOkRuns(c, r);
  ASSERT_EQ(groups.size(), 4u) << groups.dump(1);
  EXPECT_EQ(groups[0]["kind"], "failed");
  EXPECT_EQ(groups[0]["names"], json::array({"c/failed"}));
  EXPECT_TRUE(groups[0]["worst"].is_null());
  EXPECT_EQ(groups[1]["kind"], "infeasible_ticks");
  EXPECT_EQ(groups[1]["runs"], 1);
  EXPECT_EQ(groups[1]["worst"], 5);
  EXPECT_EQ(groups[2]["kind"], "lost_contact");
  EXPECT_EQ(groups[2]["names"], json::array({"c/lost_a", "c/lost_b"}));
  EXPECT_EQ(groups[2]["worst"], 0.5);  // not the infeasible run's 9 s
  EXPECT_EQ(groups[2]["unit"], "s");
  EXPECT_EQ(groups[3]["kind"], "joint_position_within_encoder_error");
  EXPECT_EQ(groups[3]["unit"], "rad");
  int total = 0;
  for (const json& g : groups) total += g["runs"].get<int>();
  EXPECT_EQ(total, 5);
  // Past the encoders' error: a joint position beyond its bounds.
  encoder.limit_events[0].extreme = 1.01;
  EXPECT_EQ(GroupNotOkRuns(c, r)[3]["kind"], "joint_position");
}

}  // namespace
}  // namespace mfstudy::study
