#pragma once

#include <array>
#include <memory>
#include <string>

#include "report/scene.h"

namespace mfstudy::report {

/// Text drawn onto an Image: FreeType rasterises "DejaVu Sans" (found by
/// fontconfig), each glyph's coverage blended over the pixels. Owns the
/// FreeType library and face; move-only, not shared between threads.
class TextOverlay {
 public:
  /// @throws std::runtime_error if the font cannot be found or loaded.
  TextOverlay();
  ~TextOverlay();
  TextOverlay(TextOverlay&&) noexcept;
  TextOverlay& operator=(TextOverlay&&) noexcept;

  /// Width and height in pixels of `text` (one line, UTF-8) at `size_px`:
  /// advance width, and ascender to descender height.
  std::array<int, 2> CalcTextSize(const std::string& text, int size_px);

  /// Draws `text` with its box's top-left corner at (x, y) (row 0 the top),
  /// over a white box of opacity `box_alpha` (0: none) 3 px wider on each
  /// side, clipped to the image.
  void Draw(Image& image, const std::string& text, int x, int y, int size_px,
            const Rgb& color, float box_alpha = 0.75f);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mfstudy::report
