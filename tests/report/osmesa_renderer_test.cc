// Tests for report/osmesa_renderer.h by probing pixels of known scenes
// (never by diffing golden images).
#include "report/osmesa_renderer.h"

#include <gif_lib.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>

#include <filesystem>
#include <fstream>

namespace mfstudy::report {
namespace {

Scene OneSphere() {
  Scene s;
  s.camera.eye = Eigen::Vector3d(0, -2, 0);
  s.camera.target = Eigen::Vector3d::Zero();
  s.camera.up = Eigen::Vector3d::UnitZ();
  s.spheres.push_back({Eigen::Vector3d::Zero(), 0.3, {0.9f, 0.1f, 0.1f}});
  return s;
}

TEST(OsMesaRendererTest, SphereInTheCentreOnWhite) {
  OsMesaRenderer renderer(200, 150);
  const Image img = renderer.Render(OneSphere());
  ASSERT_EQ(img.width, 200);
  ASSERT_EQ(img.height, 150);
  // Centre: the lit red sphere (ambient + diffuse keep red dominant, the others
  // dark).
  const auto c = img.At(100, 75);
  EXPECT_GT(c[0], 150);
  EXPECT_LT(c[1], 60);
  EXPECT_LT(c[2], 60);
  // The four inset corners are background, exactly white (cleared, never drawn
  // on).
  for (auto [x, y] : {std::pair{5, 5}, {194, 5}, {5, 144}, {194, 144}}) {
    const auto p = img.At(x, y);
    EXPECT_EQ(p[0], 255);
    EXPECT_EQ(p[1], 255);
    EXPECT_EQ(p[2], 255);
  }
}

// A capsule along x at z = +0.2 must be in the upper half of the image (row 0
// is the top).
TEST(OsMesaRendererTest, RowsAreTopFirst) {
  Scene s = OneSphere();
  s.spheres.clear();
  s.capsules.push_back({Eigen::Vector3d(-0.5, 0, 0.3),
                        Eigen::Vector3d(0.5, 0, 0.3),
                        0.05,
                        {0.1f, 0.2f, 0.8f}});
  OsMesaRenderer renderer(200, 150);
  const Image img = renderer.Render(s);
  // The capsule's projection: y_img = 75 − 0.3/2 / tan(17.5°)·75 ≈ 39.
  const auto top = img.At(100, 39), bottom = img.At(100, 111);
  EXPECT_GT(top[2], 120);
  EXPECT_LT(top[0], 80);
  EXPECT_EQ(bottom[0], 255);
}

TEST(OsMesaRendererTest, WritesPngAndGif) {
  OsMesaRenderer renderer(64, 48);
  const Image img = renderer.Render(OneSphere());
  const std::string png = ::testing::TempDir() + "sphere.png",
                    gif = ::testing::TempDir() + "sphere.gif";
  WritePng(img, png);
  WriteGif({img, img}, 10, gif);
  EXPECT_GT(std::filesystem::file_size(png), 100u);
  EXPECT_GT(std::filesystem::file_size(gif), 100u);
  std::ifstream in(gif, std::ios::binary);
  char magic[6];
  in.read(magic, 6);
  EXPECT_EQ(std::string(magic, 6), "GIF89a");
}

// The GIF's colours are the frames' own: every pixel of a grey plane and a
// red sphere, decoded with giflib, within a few levels of the rendered image
// (a fixed colour cube made the grey plane pink).
TEST(OsMesaRendererTest, GifColoursAreTrueToTheFrames) {
  Scene scene = OneSphere();
  Scene::Mesh plane;
  plane.vertices = {{-2, 1, -2}, {2, 1, -2}, {2, 1, 2}, {-2, 1, 2}};
  plane.normals = {{0, -1, 0}, {0, -1, 0}, {0, -1, 0}, {0, -1, 0}};
  plane.faces = {{0, 1, 2}, {0, 2, 3}};
  plane.color = {0.72f, 0.74f, 0.78f};
  scene.meshes.push_back(plane);
  OsMesaRenderer renderer(80, 60);
  const Image img = renderer.Render(scene);
  const std::string gif = ::testing::TempDir() + "colours.gif";
  WriteGif({img, img}, 10, gif);
  int error = 0;
  GifFileType* in = DGifOpenFileName(gif.c_str(), &error);
  ASSERT_NE(in, nullptr);
  ASSERT_EQ(DGifSlurp(in), GIF_OK);
  ASSERT_EQ(in->ImageCount, 2);
  const ColorMapObject* map = in->SColorMap;
  ASSERT_NE(map, nullptr);
  const GifByteType* raster = in->SavedImages[0].RasterBits;
  int worst = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const GifColorType c = map->Colors[raster[y * img.width + x]];
      const auto p = img.At(x, y);
      worst = std::max({worst, std::abs(c.Red - p[0]), std::abs(c.Green - p[1]),
                        std::abs(c.Blue - p[2])});
    }
  DGifCloseFile(in, &error);
  EXPECT_LE(worst, 12);
  // Readable like the PNGs (giflib creates its files owner-only).
  EXPECT_NE(std::filesystem::status(gif).permissions() &
                std::filesystem::perms::others_read,
            std::filesystem::perms::none);
}

}  // namespace
}  // namespace mfstudy::report
