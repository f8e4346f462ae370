// Tests for study/case_report/case_figures.h: the figure kinds a case gets
// (orientation error with the orientation task, RNN against JMPI where both
// ran, the path from above for a spatial arm), and the desired path drawn is
// the reference's circle (centre and radius from the study file).
#include "study/case_report/case_figures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/study/case_report/still_log.h"
#include "tests/test_utilities.h"

namespace mfstudy::study {
namespace {

// The arm at rest with an orientation error growing 0.01 rad per tick.
RunOutcome StillLogTurning(const RunConfig& cfg, int ticks) {
  RunOutcome out = testing::StillLog(cfg, ticks);
  for (int k = 0; k < ticks; ++k)
    out.log.ticks[k].orientation_error_rad = 0.01 * k;
  return out;
}

TEST(CaseFiguresTest, KindsAndTheDesiredCircle) {
  const StudyConfig study =
      LoadStudy(std::string(MFSTUDY_SOURCE_DIR) + "/data/studies/paper.json");
  const RunConfig& rnn = testing::FindRun(study, "iiwa_circle", "rnn");
  const RunConfig& jmpi = testing::FindRun(study, "iiwa_circle", "jmpi");
  const RunOutcome a = StillLogTurning(rnn, 50), b = StillLogTurning(jmpi, 50);
  const std::filesystem::path dir =
      testing::UniqueTempDir("mfstudy_case_figures_test");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::vector<std::string> paths =
      WriteCaseFigures("iiwa_circle", {&rnn, &jmpi}, {&a, &b}, dir);
  for (const char* want : {"figures/iiwa_circle_orientation_error.png",
                           "figures/iiwa_circle_rnn_vs_jmpi_joints.png",
                           "figures/iiwa_circle_rnn_trajectory.png",
                           "figures/iiwa_circle_jmpi_trajectory.png"}) {
    EXPECT_NE(std::find(paths.begin(), paths.end(), want), paths.end()) << want;
    EXPECT_GT(std::filesystem::file_size(dir / std::string(want).substr(8)),
              1000u)
        << want;
  }
  // The desired path: points at the circle's radius around its centre.
  std::ifstream dat(dir / "iiwa_circle_rnn_trajectory.dat");
  std::string line;
  std::getline(dat, line);
  ASSERT_EQ(line, "# desired");
  const Eigen::Vector2d centre = rnn.reference.center.head(2);
  const double radius = rnn.reference.cos_amplitude.norm();
  int points = 0;
  while (std::getline(dat, line) && !line.empty() && line[0] != '#') {
    std::istringstream in(line);
    Eigen::Vector2d p;
    in >> p.x() >> p.y();
    EXPECT_NEAR((p - centre).norm(), radius, 1e-8) << line;
    ++points;
  }
  EXPECT_EQ(points, 50);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace mfstudy::study
