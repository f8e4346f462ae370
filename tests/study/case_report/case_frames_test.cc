// Tests for study/case_report/case_frames.h: the arm's colour where its link must be in
// a rendered frame of the planar arm, the background elsewhere.
#include "study/case_report/case_frames.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "model/kinematics.h"
#include "tests/study/case_report/still_log.h"
#include "tests/test_utilities.h"

namespace mfstudy::study {
namespace {

using testing::StillLog;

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
  const auto corner = img.At(790, 10);  // the run's name is top left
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
      testing::UniqueTempDir("mfstudy_frames_test");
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
// at the tool, its red is in the iiwa's frame around its projection (it was
// hidden inside the opaque plane when drawn from the tool into it), and its
// size in newtons is written at its tail.
TEST(CaseFramesTest, TheForceArrowIsVisibleInContact) {
  const StudyConfig study =
      LoadStudy(std::string(MFSTUDY_SOURCE_DIR) + "/data/studies/paper.json");
  const RunConfig& cfg = testing::FindRun(study, "iiwa_set_point", "rnn");
  // The table pushes the tool up, 5 N.
  const RunOutcome out = StillLog(cfg, 1, Eigen::Vector3d(0, 0, 5));
  const report::Scene scene = MakeRunScene(cfg, out, 0);
  ASSERT_EQ(scene.arrows.size(), 1u);
  const report::Scene::Arrow& arrow = scene.arrows[0];
  const Eigen::Vector2d mid = *report::CalcPixel(
      scene.camera, 800, 600, arrow.base + 0.5 * arrow.vector);
  report::OsMesaRenderer renderer(800, 600);
  const report::Image img = renderer.Render(scene);
  auto red = [&](int x0, int y0, int x1, int y1) {
    int n = 0;
    for (int y = std::max(0, y0); y < std::min(img.height, y1); ++y)
      for (int x = std::max(0, x0); x < std::min(img.width, x1); ++x) {
        const std::array<int, 3> c = img.At(x, y);
        n += c[0] > 150 && c[1] < 80 && c[2] < 80;
      }
    return n;
  };
  const int mx = static_cast<int>(mid.x()), my = static_cast<int>(mid.y());
  EXPECT_GT(red(mx - 12, my - 25, mx + 12, my + 25), 60);
  // "5.0 N" beyond the tail, away from the head: above the arrow, in its red.
  const auto label =
      std::find_if(scene.texts.begin(), scene.texts.end(),
                   [](const report::Scene::Text& t) { return t.anchor_W; });
  ASSERT_NE(label, scene.texts.end());
  EXPECT_EQ(label->text, "5.0 N");
  const Eigen::Vector2d tail =
      *report::CalcPixel(scene.camera, 800, 600, arrow.base);
  const int tx = static_cast<int>(tail.x()), ty = static_cast<int>(tail.y());
  EXPECT_GT(red(tx - 40, ty - 40, tx + 40, ty - 3), 40);
}

// A log of `ticks` instants spread over the run, the arm at rest at q0: the
// desired path over the whole run, as the camera sees it.
RunOutcome WholeRunStill(const RunConfig& cfg, int ticks) {
  RunOutcome out = StillLog(cfg, ticks);
  for (int k = 0; k < ticks; ++k)
    out.log.ticks[k].t_s = cfg.duration_s * k / (ticks - 1);
  return out;
}

// For every case of the paper study the surface is drawn whole (no pixel of
// it on the image's border, in a render of the surface alone) and not washed
// out (well darker than the white background).
TEST(CaseFramesTest, TheSurfaceIsWholeAndNotWashedOut) {
  const StudyConfig study =
      LoadStudy(std::string(MFSTUDY_SOURCE_DIR) + "/data/studies/paper.json");
  report::OsMesaRenderer renderer(800, 600);
  std::set<std::string> cases;
  for (const RunConfig& cfg : study.runs) {
    if (!cases.insert(cfg.case_name).second) continue;
    report::Scene scene = MakeRunScene(cfg, WholeRunStill(cfg, 50), 0);
    scene.capsules.clear();
    scene.spheres.clear();
    scene.lines.clear();
    scene.arrows.clear();
    scene.texts.clear();
    scene.axes_triad = false;
    const report::Image img = renderer.Render(scene);
    int on_border = 0, surface = 0;
    double brightest_sum = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        const std::array<int, 3> c = img.At(x, y);
        if (c[0] == 255 && c[1] == 255 && c[2] == 255) continue;
        ++surface;
        brightest_sum += std::max({c[0], c[1], c[2]});
        on_border +=
            x < 2 || y < 2 || x >= img.width - 2 || y >= img.height - 2;
      }
    EXPECT_EQ(on_border, 0) << cfg.case_name;
    EXPECT_GT(surface, img.width * img.height / 100) << cfg.case_name;
    EXPECT_LT(brightest_sum / std::max(surface, 1), 215) << cfg.case_name;
  }
  EXPECT_GE(cases.size(), 6u);
}

// Every frame names its run and time top left and keys its colours bottom
// right: text ink there that the same scene without its texts lacks.
TEST(CaseFramesTest, EveryFrameSaysWhatItShows) {
  const StudyConfig study =
      LoadStudy(std::string(MFSTUDY_SOURCE_DIR) + "/data/studies/paper.json");
  const RunConfig& cfg = testing::FindRun(study, "iiwa_circle", "rnn");
  const RunOutcome out = WholeRunStill(cfg, 31);
  report::Scene scene = MakeRunScene(cfg, out, 30);
  std::vector<std::string> texts;
  for (const report::Scene::Text& t : scene.texts) texts.push_back(t.text);
  EXPECT_THAT(texts, ::testing::Contains("iiwa_circle / rnn"));
  char time[32];
  std::snprintf(time, sizeof time, "t = %.2f s", cfg.duration_s);
  EXPECT_THAT(texts, ::testing::Contains(std::string(time)));
  EXPECT_THAT(texts, ::testing::Contains("force on the surface, 20 mm per N"));
  EXPECT_TRUE(scene.axes_triad);
  report::OsMesaRenderer renderer(800, 600);
  const report::Image with = renderer.Render(scene);
  scene.texts.clear();
  const report::Image without = renderer.Render(scene);
  auto changed = [&](int x0, int y0, int x1, int y1) {
    int n = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) n += with.At(x, y) != without.At(x, y);
    return n;
  };
  EXPECT_GT(changed(0, 0, 250, 70), 300);       // run and time
  EXPECT_GT(changed(500, 500, 800, 600), 300);  // the key
}

}  // namespace
}  // namespace mfstudy::study
