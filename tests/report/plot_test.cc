// Tests for report/plot.h by probing the PNG gnuplot draws: the background
// where nothing is drawn, the first series' colour where its curve must be.
#include "report/plot.h"

#include <gtest/gtest.h>
#include <png.h>

#include <array>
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

}  // namespace
}  // namespace mfstudy::report
