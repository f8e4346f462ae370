// Tests for study/case_report/case_frames.h: the arm's colour where its link must be in
// a rendered frame of the planar arm, the background elsewhere.
#include "study/case_report/case_frames.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "model/kinematics.h"
#include "tests/test_utilities.h"

namespace mfstudy::study {
namespace {

// A log of `ticks` records of the arm at rest at q0, `f_W` on the tool.
RunOutcome StillLog(const RunConfig& cfg, int ticks,
                    const Eigen::Vector3d& f_W = Eigen::Vector3d::Zero()) {
  const int n = cfg.robot_model().num_dofs();
  RunOutcome out;
  out.log.num_dofs = n;
  for (int k = 0; k < ticks; ++k) {
    TickRecord r;
    r.t_s = k / cfg.control_rate_hz;
    r.q = cfg.q0;
    r.w = r.dq = r.tau = r.motor = Eigen::VectorXd::Zero(n);
    r.p_W = model::CalcChainPose(cfg.robot_model(), cfg.q0).X_WT.translation();
    r.f_W = f_W;
    out.log.ticks.push_back(r);
  }
  return out;
}

TEST(CaseFramesTest, LinkIsDrawnWhereItProjects) {
  const StudyConfig study =
      LoadStudy(std::string(MFSTUDY_SOURCE_DIR) + "/data/studies/paper.json");
  const RunConfig& cfg = testing::FindRun(study, "planar_fixed_point", "rnn");
  const RunOutcome out = StillLog(cfg, 1);
  const model::ChainPose pose = model::CalcChainPose(cfg.robot_model(), cfg.q0);
  const report::Scene scene = MakeRunScene(cfg, out, 0);
  report::OsMesaRenderer renderer(800, 600);
  const report::Image img = renderer.Render(scene);
  // Pinhole projection of the midpoint of link 2 (joint 2 to joint 3), seen
  // from the planar camera looking down −z with y up.
  const Eigen::Vector3d mid = 0.5 * (pose.p_WJ[1] + pose.p_WJ[2]);
  const auto& cam = scene.camera;
  const double depth = cam.eye.z() - mid.z();
  const double f = 300.0 / std::tan(cam.fov_deg * M_PI /
                                    360.0);  // pixels per unit at depth 1
  const int px =
      static_cast<int>(std::lround(400 + f * (mid.x() - cam.eye.x()) / depth));
  const int py =
      static_cast<int>(std::lround(300 - f * (mid.y() - cam.eye.y()) / depth));
  const auto link = img.At(px, py);
  // Link orange (0.95, 0.55, 0.15) lit: red high, blue low.
  EXPECT_GT(link[0], 150) << px << "," << py;
  EXPECT_LT(link[2], 90) << px << "," << py;
  EXPECT_GT(link[0] - link[2], 100);
  const auto corner = img.At(10, 10);
  EXPECT_EQ(corner[0], 255);
  EXPECT_EQ(corner[1], 255);
  EXPECT_EQ(corner[2], 255);
}

// frames_s: [] draws no stills and report.animation false no GIF; left out,
// six stills and the GIF.
TEST(CaseFramesTest, FramesAndAnimationAsTheStudyAsks) {
  const StudyConfig study =
      LoadStudy(std::string(MFSTUDY_SOURCE_DIR) + "/data/studies/paper.json");
  RunConfig cfg = testing::FindRun(study, "planar_fixed_point", "rnn");
  const RunOutcome out = StillLog(cfg, 3);
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "mfstudy_frames_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  auto count = [&](const RunConfig& c) {
    const std::vector<std::string> paths =
        WriteCaseFrames("case", {&c}, {&out}, dir);
    int stills = 0, gifs = 0;
    for (const std::string& p : paths) {
      stills += p.size() > 4 && p.compare(p.size() - 4, 4, ".png") == 0;
      gifs += p.size() > 4 && p.compare(p.size() - 4, 4, ".gif") == 0;
    }
    return std::pair{stills, gifs};
  };
  ASSERT_FALSE(cfg.frame_times_s.has_value());
  EXPECT_EQ(count(cfg), (std::pair{6, 1}));
  cfg.frame_times_s = std::vector<double>{};
  EXPECT_EQ(count(cfg), (std::pair{0, 1}));
  cfg.report.animation = false;
  EXPECT_EQ(count(cfg), (std::pair{0, 0}));
  std::filesystem::remove_all(dir);
}

// In contact the force arrow is seen: drawn outside the plane with its head
// at the tool, its red is in the iiwa's frame (it was hidden inside the
// opaque plane when drawn from the tool into it).
TEST(CaseFramesTest, TheForceArrowIsVisibleInContact) {
  const StudyConfig study =
      LoadStudy(std::string(MFSTUDY_SOURCE_DIR) + "/data/studies/paper.json");
  const RunConfig& cfg = testing::FindRun(study, "iiwa_set_point", "rnn");
  // The table pushes the tool up, 5 N.
  const RunOutcome out = StillLog(cfg, 1, Eigen::Vector3d(0, 0, 5));
  report::OsMesaRenderer renderer(800, 600);
  const report::Image img = renderer.Render(MakeRunScene(cfg, out, 0));
  int red = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const std::array<int, 3> c = img.At(x, y);
      red += c[0] > 150 && c[1] < 80 && c[2] < 80;
    }
  EXPECT_GT(red, 100);
}

}  // namespace
}  // namespace mfstudy::study
