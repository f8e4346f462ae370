// Tests for report/osmesa_renderer.h by probing pixels of known scenes
// (never by diffing golden images).
#include "report/osmesa_renderer.h"

#include <gif_lib.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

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

// Frames of many colours (a gradient turning with k), so that the
// quantizer's median cut sorts a lot.
std::vector<Image> Gradient(int seed) {
  std::vector<Image> frames;
  for (int k = 0; k < 6; ++k) {
    Image img{120, 90, std::vector<unsigned char>(3 * 120 * 90)};
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        unsigned char* p = &img.rgb[3 * (y * img.width + x)];
        p[0] = static_cast<unsigned char>(2 * x + 17 * k + seed);
        p[1] = static_cast<unsigned char>(3 * y + 5 * seed);
        p[2] = static_cast<unsigned char>(x * y / 40 + 29 * k);
      }
    frames.push_back(std::move(img));
  }
  return frames;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// The report writes its cases' animations on a pool of threads: two GIFs
// written at once must be the GIFs written one after the other (giflib's
// quantizer keeps state in a static variable).
TEST(OsMesaRendererTest, GifsWrittenAtOnceAreTheGifsWrittenAlone) {
  const std::vector<Image> a = Gradient(1), b = Gradient(90);
  const std::string dir = ::testing::TempDir();
  WriteGif(a, 10, dir + "alone_a.gif");
  WriteGif(b, 10, dir + "alone_b.gif");
  const std::string alone_a = Slurp(dir + "alone_a.gif"),
                    alone_b = Slurp(dir + "alone_b.gif");
  ASSERT_NE(alone_a, alone_b);
  for (int round = 0; round < 20; ++round) {
    std::thread other([&] { WriteGif(b, 10, dir + "together_b.gif"); });
    WriteGif(a, 10, dir + "together_a.gif");
    other.join();
    ASSERT_TRUE(Slurp(dir + "together_a.gif") == alone_a) << "round " << round;
    ASSERT_TRUE(Slurp(dir + "together_b.gif") == alone_b) << "round " << round;
  }
}

// CalcPixel, a pinhole model in plain arithmetic, predicts where GL draws:
// the centroid of a small sphere's pixels off the view's axis.
TEST(OsMesaRendererTest, CalcPixelIsWhereTheRendererDraws) {
  Scene s = OneSphere();
  s.camera.eye = Eigen::Vector3d(0.3, -2.5, 0.4);
  s.spheres[0] = {Eigen::Vector3d(0.35, 0.1, -0.2), 0.03, {0.9f, 0.1f, 0.1f}};
  OsMesaRenderer renderer(320, 240);
  const Image img = renderer.Render(s);
  double sx = 0, sy = 0;
  int count = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const auto c = img.At(x, y);
      if (c[0] > 100 && c[1] < 100) {
        sx += x + 0.5;
        sy += y + 0.5;
        ++count;
      }
    }
  ASSERT_GT(count, 10);
  const std::optional<Eigen::Vector2d> p =
      CalcPixel(s.camera, 320, 240, s.spheres[0].center);
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(p->x(), sx / count, 0.7);
  EXPECT_NEAR(p->y(), sy / count, 0.7);
  EXPECT_FALSE(CalcPixel(s.camera, 320, 240, Eigen::Vector3d(0.3, -3, 0.4))
                   .has_value());  // behind the eye
}

// The triad sits in the bottom-left corner: red, green and blue there, and
// only there (the rest of the image is the red sphere and white).
TEST(OsMesaRendererTest, AxesTriadInTheCorner) {
  Scene s = OneSphere();
  s.spheres.clear();
  s.camera.eye = Eigen::Vector3d(2, -2, 1.2);
  s.axes_triad = true;
  OsMesaRenderer renderer(400, 300);
  const Image img = renderer.Render(s);
  int in_corner[3] = {0, 0, 0}, elsewhere = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const auto c = img.At(x, y);
      const int top = std::max({c[0], c[1], c[2]});
      const int k = top == c[0] ? 0 : top == c[1] ? 1 : 2;
      const bool coloured =
          top > 100 && top - std::min({c[0], c[1], c[2]}) > 80;
      if (!coloured) continue;
      if (x < 70 && y > 230)
        ++in_corner[k];
      else
        ++elsewhere;
    }
  for (int k = 0; k < 3; ++k) EXPECT_GT(in_corner[k], 15) << "axis " << k;
  EXPECT_EQ(elsewhere, 0);
}

// Text is drawn where asked: in a corner, or right of an anchor's projection.
TEST(OsMesaRendererTest, TextAtCornersAndAnchors) {
  Scene s = OneSphere();
  s.spheres.clear();
  auto put = [&s](const char* text, Eigen::Vector2d corner) {
    Scene::Text t;
    t.text = text;
    t.corner = corner;
    t.size = 0.06;
    s.texts.push_back(t);
  };
  put("top left", {0.02, 0.02});
  put("bottom right", {-0.02, -0.02});
  const Eigen::Vector3d anchor(-0.4, 0, 0.1);
  put("here", {0, 0});
  s.texts.back().anchor_W = anchor;
  OsMesaRenderer renderer(400, 300);
  const Image img = renderer.Render(s);
  auto ink = [&](int x0, int y0, int x1, int y1) {
    int n = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) n += img.At(x, y)[0] < 100;
    return n;
  };
  EXPECT_GT(ink(0, 0, 120, 30), 30);
  EXPECT_GT(ink(260, 270, 400, 300), 30);
  const Eigen::Vector2d at = *CalcPixel(s.camera, 400, 300, anchor);
  const int ax = static_cast<int>(at.x()), ay = static_cast<int>(at.y());
  EXPECT_GT(ink(ax, ay - 10, ax + 60, ay + 10), 20);
  EXPECT_EQ(ink(ax - 40, ay - 10, ax, ay + 10), 0);  // nothing left of it
  int total = 0;
  for (int y = 0; y < 300; ++y)
    for (int x = 0; x < 400; ++x) total += img.At(x, y)[0] < 100;
  EXPECT_EQ(total, ink(0, 0, 120, 30) + ink(260, 270, 400, 300) +
                       ink(ax, ay - 10, ax + 60, ay + 10));
}

// A path on a surface and a second one a hair inside it: both are seen, the
// later one on top (it used to lose the depth test to the first).
TEST(OsMesaRendererTest, LaterLinesWinOverSurfacesAndEarlierLines) {
  Scene s = OneSphere();
  s.spheres.clear();
  Scene::Mesh plane;
  plane.vertices = {{-1, 0, -1}, {1, 0, -1}, {1, 0, 1}, {-1, 0, 1}};
  plane.normals.assign(4, Eigen::Vector3d(0, -1, 0));
  plane.faces = {{0, 1, 2}, {0, 2, 3}};
  plane.color = {0.5f, 0.5f, 0.5f};
  s.meshes.push_back(plane);
  Scene::Polyline desired{{{-0.5, 0, 0}, {0.5, 0, 0}}, {0.1f, 0.6f, 0.2f}, 4};
  Scene::Polyline actual{
      {{-0.5, 1e-4, 0}, {0.5, 1e-4, 0}}, {0.1f, 0.3f, 0.9f}, 2};
  s.lines = {desired, actual};
  OsMesaRenderer renderer(200, 150);
  const Image img = renderer.Render(s);
  int green = 0, blue = 0;
  for (int y = 65; y < 85; ++y) {
    const auto c = img.At(100, y);
    green += c[1] > 120 && c[0] < 60 && c[2] < 90;
    blue += c[2] > 180 && c[0] < 60;
  }
  EXPECT_GE(blue, 1);
  EXPECT_GE(green, 1);
}

// A label kept away from a point (an arrow's head): on the far side of the
// anchor from it, left when the head is to the right, above when below.
TEST(OsMesaRendererTest, LabelsSitAwayFromWhatTheyLabel) {
  const Eigen::Vector3d anchor(0, 0, 0);
  for (const Eigen::Vector3d& head :
       {Eigen::Vector3d(0.3, 0, 0), Eigen::Vector3d(0, 0, -0.3)}) {
    Scene s = OneSphere();
    s.spheres.clear();
    Scene::Text t;
    t.text = "5.0 N";
    t.anchor_W = anchor;
    t.away_from_W = head;
    t.size = 0.06;
    s.texts.push_back(t);
    OsMesaRenderer renderer(400, 300);
    const Image img = renderer.Render(s);
    const Eigen::Vector2d a = *CalcPixel(s.camera, 400, 300, anchor),
                          h = *CalcPixel(s.camera, 400, 300, head);
    // Ink on the anchor's side of the line through it across the head's
    // direction, none on the head's side.
    const Eigen::Vector2d d = (h - a).normalized();
    int toward = 0, away = 0;
    for (int y = 0; y < 300; ++y)
      for (int x = 0; x < 400; ++x) {
        if (img.At(x, y)[0] >= 100) continue;
        (d.dot(Eigen::Vector2d(x + 0.5, y + 0.5) - a) > 0 ? toward : away)++;
      }
    EXPECT_EQ(toward, 0) << head.transpose();
    EXPECT_GT(away, 30) << head.transpose();
  }
}

// The force arrow stays on top of a path that runs along it (the tool's
// approach path lies on the arrow's line) and of the surface it points into.
TEST(OsMesaRendererTest, ArrowsAreDrawnOverLinesAndSurfaces) {
  Scene s = OneSphere();
  s.spheres.clear();
  s.capsules.push_back({{0, 0, -0.5}, {0, 0, 0.5}, 0.1, {0.9f, 0.6f, 0.2f}});
  s.lines.push_back({{{0, 0, -0.4}, {0, 0, 0.4}}, {0.1f, 0.3f, 0.9f}, 3});
  s.arrows.push_back({{0, 0, 0.3}, {0, 0, -0.6}, 0.015, {0.85f, 0.1f, 0.1f}});
  OsMesaRenderer renderer(200, 150);
  const Image img = renderer.Render(s);
  for (double z : {0.2, 0.0, -0.1}) {
    const Eigen::Vector2d p = *CalcPixel(s.camera, 200, 150, {0, 0, z});
    const auto c = img.At(static_cast<int>(p.x()), static_cast<int>(p.y()));
    EXPECT_GT(c[0], 150) << z;
    EXPECT_LT(c[2], 80) << z;
  }
}

}  // namespace
}  // namespace mfstudy::report
