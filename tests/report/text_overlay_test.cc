// Tests for report/text_overlay.h: where the glyphs' ink falls, measured on
// a blank image, against the sizes the overlay reports.
#include "report/text_overlay.h"

#include <gtest/gtest.h>

namespace mfstudy::report {
namespace {

Image White(int w, int h) {
  Image img;
  img.width = w;
  img.height = h;
  img.rgb.assign(static_cast<size_t>(w) * h * 3, 255);
  return img;
}

// The bounding box of pixels darker than `level` (any channel): x0, y0, x1, y1.
std::array<int, 4> InkBox(const Image& img, int level = 128) {
  std::array<int, 4> box{img.width, img.height, -1, -1};
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const auto c = img.At(x, y);
      if (std::min({c[0], c[1], c[2]}) < level) {
        box = {std::min(box[0], x), std::min(box[1], y), std::max(box[2], x),
               std::max(box[3], y)};
      }
    }
  return box;
}

TEST(TextOverlayTest, InkLiesInsideTheReportedBox) {
  TextOverlay text;
  Image img = White(300, 80);
  const auto [w, h] = text.CalcTextSize("Hxg 12.5 N", 20);
  EXPECT_GT(w, 60);
  EXPECT_LT(w, 160);
  EXPECT_GE(h, 20);
  EXPECT_LE(h, 30);
  text.Draw(img, "Hxg 12.5 N", 40, 20, 20, {0, 0, 0}, 0.0f);
  const auto ink = InkBox(img);
  ASSERT_GE(ink[2], 0) << "no ink";
  EXPECT_GE(ink[0], 40);
  EXPECT_LE(ink[2], 40 + w);
  EXPECT_GE(ink[1], 20);
  EXPECT_LE(ink[3], 20 + h);
  // The ink spans most of the advance width and the capital's height.
  EXPECT_GT(ink[2] - ink[0], w * 3 / 4);
  EXPECT_GT(ink[3] - ink[1], h / 2);
}

// Advances add up: "HH" is twice as wide as "H" (no kerning between equal
// capitals), and the height does not depend on the text.
TEST(TextOverlayTest, WidthsAddUp) {
  TextOverlay text;
  const auto one = text.CalcTextSize("H", 30),
             two = text.CalcTextSize("HH", 30);
  EXPECT_EQ(two[0], 2 * one[0]);
  EXPECT_EQ(two[1], one[1]);
  EXPECT_GT(text.CalcTextSize("H", 60)[0], one[0] * 3 / 2);
}

TEST(TextOverlayTest, ColourBoxAndClipping) {
  TextOverlay text;
  Image img = White(200, 60);
  for (unsigned char& c : img.rgb) c = 0;  // black
  text.Draw(img, "tool", 20, 10, 24, {0.9f, 0.1f, 0.1f}, 0.75f);
  // The white box 75 % opaque over black: 191 just inside its edge.
  EXPECT_NEAR(img.At(18, 11)[1], 191, 1);
  // Far from the box: untouched.
  EXPECT_EQ(img.At(190, 55)[0], 0);
  // Red ink where the glyphs are.
  int red = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const auto c = img.At(x, y);
      red += c[0] > 200 && c[1] < 90;
    }
  EXPECT_GT(red, 20);
  // Text partly or wholly outside the image, and malformed UTF-8, draw what
  // fits and nothing else.
  text.Draw(img, "outside", -50, -10, 24, {0, 0, 1});
  text.Draw(img, "far", 5000, 5000, 24, {0, 0, 1});
  text.Draw(img, std::string("\xff\xc3(\xe2\x80", 5) + "τ‖F‖", 100, 30, 16,
            {0, 0, 0});
}

}  // namespace
}  // namespace mfstudy::report
