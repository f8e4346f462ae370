#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace mfstudy::report {

/// Colours in [0, 1].
struct Rgb {
  float r{0}, g{0}, b{0};
};

/// A plain description of what a frame shows (MuJoCo's abstract scene):
/// built without GL, rendered by OsMesaRenderer. World frame, metres.
struct Scene {
  struct Camera {
    Eigen::Vector3d eye{1, 1, 1}, target{0, 0, 0}, up{0, 0, 1};
    double fov_deg{35};
  } camera;
  struct Capsule {  ///< a link: a cylinder with round ends
    Eigen::Vector3d p0, p1;
    double radius;
    Rgb color;
  };
  struct Sphere {
    Eigen::Vector3d center;
    double radius;
    Rgb color;
  };
  struct Mesh {  ///< a surface: triangles with per-vertex normals
    std::vector<Eigen::Vector3d> vertices, normals;
    std::vector<std::array<int, 3>> faces;
    Rgb color;
  };
  struct Polyline {
    std::vector<Eigen::Vector3d> points;
    Rgb color;
    float width_px{2};
  };
  struct Arrow {  ///< e.g. the contact force
    Eigen::Vector3d base, vector;
    double radius;
    Rgb color;
  };
  /// Text over the image (report::TextOverlay, on a white box 75 % opaque).
  struct Text {
    std::string text;
    /// Top-left corner as fractions of the image's width and height, row 0
    /// the top; a negative fraction places the text's far side that far from
    /// the right or bottom edge.
    Eigen::Vector2d corner{0.01, 0.01};
    /// If set, the text starts just right of this point's projection and
    /// `corner` is not used.
    std::optional<Eigen::Vector3d> anchor_W;
    /// With `anchor_W`: the text sits beside the anchor on the side away
    /// from this point's projection (an arrow's head), so that it does not
    /// cover what joins the two.
    std::optional<Eigen::Vector3d> away_from_W;
    Rgb color;
    /// Text height as a fraction of the image's height.
    double size{0.033};
  };
  std::vector<Capsule> capsules;
  std::vector<Sphere> spheres;
  std::vector<Mesh> meshes;
  std::vector<Polyline> lines;
  std::vector<Arrow> arrows;
  std::vector<Text> texts;
  /// A small triad of the world axes (x red, y green, z blue, labelled) in
  /// the bottom-left corner, turned as the camera sees the world.
  bool axes_triad{false};
  Rgb background{1, 1, 1};
};

/// An 8-bit RGB image, top row first.
struct Image {
  int width{0}, height{0};
  std::vector<unsigned char> rgb;
  std::array<int, 3> At(int x, int y) const {
    const size_t i = 3 * (static_cast<size_t>(y) * width + x);
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

}  // namespace mfstudy::report
