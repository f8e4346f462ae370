// Tests for report/plot.h by probing the PNG gnuplot draws: the background
// where nothing is drawn, the first series' colour where its curve must be.
#include "report/plot.h"

#include <gtest/gtest.h>
#include <png.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <vector>

namespace mfstudy::report {
namespace {

struct Rgba {
  int width{0}, height{0};
  std::vector<unsigned char> px;
  std::array<int, 3> At(int x, int y) const {
    const size_t i = 4 * (static_cast<size_t>(y) * width + x);
    return {px[i], px[i + 1], px[i + 2]};
  }
};

Rgba ReadPng(const std::string& path) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  EXPECT_TRUE(png_image_begin_read_from_file(&image, path.c_str())) << path;
  image.format = PNG_FORMAT_RGBA;
  Rgba out;
  out.width = image.width;
  out.height = image.height;
  out.px.resize(PNG_IMAGE_SIZE(image));
  EXPECT_TRUE(
      png_image_finish_read(&image, nullptr, out.px.data(), 0, nullptr));
  return out;
}

TEST(PlotTest, CurveWhereItMustBeOnAWhiteBackground) {
  LinePlot plot;
  plot.title = "probe_test";
  plot.x_label = "t [s]";
  plot.y_label = "y [m]";
  plot.series = {{"level", {0.0, 1.0}, {0.5, 0.5}}};
  plot.fixed_axes = {0.0, 1.0, 0.0, 1.0};
  plot.width_px = 400;
  plot.height_px = 300;
  const std::string dir = ::testing::TempDir();
  WriteLinePlot(plot, dir, "probe");
  const Rgba img = ReadPng(dir + "/probe.png");
  ASSERT_EQ(img.width, 400);
  ASSERT_EQ(img.height, 300);
  // y = 0.5 lies half-way up a plot area from 10 % to 90 % of the height: row
  // 150. The 2 px antialiased line covers it within ±2 rows; at least one pixel
  // there must be the series colour #1f77b4 (31, 119, 180) to ±40 per channel.
  bool found = false;
  for (int y = 147; y <= 153; ++y) {
    const auto p = img.At(300, y);
    found |= std::abs(p[0] - 31) < 40 && std::abs(p[1] - 119) < 40 &&
             std::abs(p[2] - 180) < 40;
  }
  EXPECT_TRUE(found);
  // Inside the plot area but far from the curve (and off the grid lines):
  // white.
  const auto empty = img.At(130, 60);
  EXPECT_EQ(empty[0], 255);
  EXPECT_EQ(empty[1], 255);
  EXPECT_EQ(empty[2], 255);
  EXPECT_TRUE(std::filesystem::exists(dir + "/probe.gp"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/probe.dat"));
}

// gnuplot reads a file name starting with '<' or '|' as a command: whatever
// the stem, the plot's files are files and nothing is run.
TEST(PlotTest, StemIsNeverACommand) {
  namespace fs = std::filesystem;
  const std::string dir = ::testing::TempDir() + "plot_stem";
  fs::remove_all(dir);
  fs::create_directories(dir);
  LinePlot plot;
  plot.series = {{"s", {0, 1}, {0, 1}}};
  for (const std::string stem :
       {"<touch pwned_lt;echo ", "|touch pwned_bar;x"}) {
    WriteLinePlot(plot, dir, stem);
    EXPECT_TRUE(fs::exists(fs::path(dir) / (stem + ".png"))) << stem;
  }
  for (const char* f : {"pwned_lt", "pwned_bar"}) {
    EXPECT_FALSE(fs::exists(fs::path(dir) / f));
    EXPECT_FALSE(fs::exists(f));
  }
}

// Limit lines at the data's extremes are drawn inside the plot area, where
// the 8 % margins put them, not on its border: the border found as the
// longest dark runs, the dashed limits as partly dark rows between them.
TEST(PlotTest, LimitLinesLieInsideThePlotArea) {
  LinePlot plot;
  plot.title = "limits";
  plot.x_label = "t [s]";
  plot.y_label = "q [rad]";
  Series curve{"q", {}, {}};
  for (int k = 0; k <= 100; ++k) {
    curve.x.push_back(k / 10.0);
    curve.y.push_back(std::sin(k / 10.0));
  }
  plot.series = {curve,
                 {"lower limit", {0, 10}, {-2, -2}},
                 {"upper limit", {0, 10}, {2, 2}}};
  plot.dashed_tail = 2;
  const std::string dir = ::testing::TempDir();
  WriteLinePlot(plot, dir, "limits");
  const Rgba img = ReadPng(dir + "/limits.png");
  auto dark = [&](int x, int y) {
    const auto c = img.At(x, y);
    return std::max({c[0], c[1], c[2]}) < 110;
  };
  // The plot area's left and right borders: the outermost columns dark over
  // more than half the image's height (the key's box is shorter).
  int left = -1, right = -1;
  for (int x = 0; x < img.width; ++x) {
    int n = 0;
    for (int y = 0; y < img.height; ++y) n += dark(x, y);
    if (n > img.height / 2) {
      if (left < 0) left = x;
      right = x;
    }
  }
  ASSERT_GT(left, 0);
  ASSERT_GT(right, left + 200);
  // Rows between them: the borders nearly all dark, dashed lines partly.
  std::vector<int> border, dashed;
  const int span = right - left - 20;
  for (int y = 0; y < img.height; ++y) {
    int n = 0;
    for (int x = left + 10; x < right - 10; ++x) n += dark(x, y);
    if (n > 0.9 * span)
      border.push_back(y);
    else if (n > 0.2 * span)
      dashed.push_back(y);
  }
  ASSERT_GE(border.size(), 2u);
  const int top = border.front(), bottom = border.back();
  ASSERT_GT(bottom - top, 200);
  // The data span [−2, 2] grows by 8 % of it on each side: the upper limit
  // lies 0.32 / 4.64 of the height below the top border, the lower as far
  // above the bottom one.
  const double inset = 0.32 / 4.64 * (bottom - top);
  int near_top = 0, near_bottom = 0;
  for (int y : dashed) {
    EXPECT_GT(y, top + 5);
    EXPECT_LT(y, bottom - 5);
    near_top += std::abs(y - (top + inset)) <= 3;
    near_bottom += std::abs(y - (bottom - inset)) <= 3;
  }
  EXPECT_GE(near_top, 1);
  EXPECT_GE(near_bottom, 1);
}

}  // namespace
}  // namespace mfstudy::report
