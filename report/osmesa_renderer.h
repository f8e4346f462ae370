#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "report/scene.h"

namespace mfstudy::report {

/// Offscreen OpenGL (Mesa's OSMesa, llvmpipe) rendering of a Scene with
/// fixed-function lighting. Move-only; owns its context and buffer.
class OsMesaRenderer {
 public:
  /// @throws std::runtime_error if OSMesa cannot create or bind a context.
  OsMesaRenderer(int width, int height);
  ~OsMesaRenderer();
  OsMesaRenderer(OsMesaRenderer&&) noexcept;
  OsMesaRenderer& operator=(OsMesaRenderer&&) noexcept;

  Image Render(const Scene& scene);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Where `camera` projects `p_W` in a width × height image rendered by
/// OsMesaRenderer: (column, row) in pixels, row 0 the top, pixel (i, j)
/// covering [i, i+1) × [j, j+1). Behind the camera: nullopt.
std::optional<Eigen::Vector2d> CalcPixel(const Scene::Camera& camera, int width,
                                         int height,
                                         const Eigen::Vector3d& p_W);

/// Writes a PNG with libpng. @throws std::runtime_error.
void WritePng(const Image& image, const std::string& path);

/// Writes an animated GIF with giflib (one palette for all frames by median
/// cut, no dithering), `delay_cs` hundredths of a second per frame, looping.
/// @throws std::runtime_error.
void WriteGif(const std::vector<Image>& frames, int delay_cs,
              const std::string& path);

}  // namespace mfstudy::report
