// Offscreen rendering with OSMesa; OSMesa and GL stay in this file. Never link
// libGL/libOpenGL into the same program: GL calls would go to glvnd.
#include "report/osmesa_renderer.h"

#include <GL/gl.h>
#include <GL/glu.h>
#include <GL/osmesa.h>
#include <gif_lib.h>
#include <png.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <optional>
#include <stdexcept>

#include "report/text_overlay.h"

namespace mfstudy::report {
namespace {

void Color(const Rgb& c) { glColor3f(c.r, c.g, c.b); }

// Rotates +z onto `d` (unit) for gluCylinder, which draws along +z.
void AlignZ(const Eigen::Vector3d& d) {
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d axis = z.cross(d);
  const double angle = std::atan2(axis.norm(), z.dot(d));
  if (axis.norm() > 1e-12) {
    glRotated(angle * 180.0 / M_PI, axis.x(), axis.y(), axis.z());
  } else if (d.z() < 0) {
    glRotated(180.0, 1, 0, 0);
  }
}

void DrawCylinder(GLUquadric* q, const Eigen::Vector3d& p0,
                  const Eigen::Vector3d& p1, double r0, double r1) {
  const Eigen::Vector3d d = p1 - p0;
  const double len = d.norm();
  if (len < 1e-12) return;
  glPushMatrix();
  glTranslated(p0.x(), p0.y(), p0.z());
  AlignZ(d / len);
  gluCylinder(q, r0, r1, len, 24, 1);
  glPopMatrix();
}

void DrawSphere(GLUquadric* q, const Eigen::Vector3d& c, double r) {
  glPushMatrix();
  glTranslated(c.x(), c.y(), c.z());
  gluSphere(q, r, 24, 16);
  glPopMatrix();
}

// A lit arrow from `base` along `vector`: a shaft and a cone 4 radii long.
void DrawArrow(GLUquadric* q, const Eigen::Vector3d& base,
               const Eigen::Vector3d& vector, double radius) {
  const double len = vector.norm();
  if (len < 1e-9) return;
  const Eigen::Vector3d tip = base + vector,
                        neck =
                            base + vector * std::max(0.0, 1 - 4 * radius / len);
  DrawCylinder(q, base, neck, radius, radius);
  DrawCylinder(q, neck, tip, 2.2 * radius, 0.0);
}

// The triad's square viewport: side and margin in pixels.
struct TriadBox {
  int side, margin;
};
TriadBox CalcTriadBox(int height) {
  return {std::max(40, height / 6), std::max(4, height / 100)};
}

// The world axes from the camera's direction, orthographic, in the
// bottom-left corner over the scene; returns the axis tips' pixels (top row
// 0) for their labels.
std::array<Eigen::Vector2d, 3> DrawTriad(GLUquadric* q,
                                         const Scene::Camera& cam, int width,
                                         int height) {
  const TriadBox box = CalcTriadBox(height);
  glEnable(GL_SCISSOR_TEST);
  glScissor(box.margin, box.margin, box.side, box.side);
  glClear(GL_DEPTH_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);
  glViewport(box.margin, box.margin, box.side, box.side);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  constexpr double kHalf = 1.45;
  glOrtho(-kHalf, kHalf, -kHalf, kHalf, -10, 10);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  const Eigen::Vector3d d = (cam.eye - cam.target).normalized();
  gluLookAt(3 * d.x(), 3 * d.y(), 3 * d.z(), 0, 0, 0, cam.up.x(), cam.up.y(),
            cam.up.z());
  const Rgb colors[3] = {
      {0.85f, 0.15f, 0.15f}, {0.15f, 0.65f, 0.15f}, {0.15f, 0.3f, 0.9f}};
  GLdouble model[16], projection[16];
  GLint viewport[4];
  glGetDoublev(GL_MODELVIEW_MATRIX, model);
  glGetDoublev(GL_PROJECTION_MATRIX, projection);
  glGetIntegerv(GL_VIEWPORT, viewport);
  std::array<Eigen::Vector2d, 3> tips;
  for (int k = 0; k < 3; ++k) {
    Color(colors[k]);
    const Eigen::Vector3d axis = Eigen::Vector3d::Unit(k);
    DrawArrow(q, Eigen::Vector3d::Zero(), axis, 0.07);
    GLdouble wx, wy, wz;
    gluProject(1.3 * axis.x(), 1.3 * axis.y(), 1.3 * axis.z(), model,
               projection, viewport, &wx, &wy, &wz);
    tips[k] = Eigen::Vector2d(wx, height - wy);
  }
  glViewport(0, 0, width, height);
  return tips;
}

// A text height given as a fraction of the image's height, in pixels (9 at
// least, so small frames stay legible).
int CalcTextPixels(double fraction, int height) {
  return std::max(9, static_cast<int>(fraction * height + 0.5));
}

}  // namespace

std::optional<Eigen::Vector2d> CalcPixel(const Scene::Camera& cam, int width,
                                         int height,
                                         const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d f = (cam.target - cam.eye).normalized(),
                        r = f.cross(cam.up).normalized(), u = r.cross(f),
                        d = p_W - cam.eye;
  const double z = d.dot(f);
  if (z <= 0) return std::nullopt;
  const double focal = 0.5 * height / std::tan(cam.fov_deg * M_PI / 360.0);
  return Eigen::Vector2d(0.5 * width + focal * d.dot(r) / z,
                         0.5 * height - focal * d.dot(u) / z);
}

struct OsMesaRenderer::Impl {
  OSMesaContext context{nullptr};
  std::vector<unsigned char> buffer;  // RGBA, bottom row first
  int width, height;
  GLUquadric* quadric{nullptr};
  std::optional<TextOverlay> text;  // loaded at the first text drawn

  Impl(int w, int h)
      : buffer(static_cast<size_t>(w) * h * 4), width(w), height(h) {
    context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
    if (!context) throw std::runtime_error("OSMesaCreateContextExt failed");
    if (!OSMesaMakeCurrent(context, buffer.data(), GL_UNSIGNED_BYTE, w, h)) {
      OSMesaDestroyContext(context);
      throw std::runtime_error("OSMesaMakeCurrent failed");
    }
    quadric = gluNewQuadric();
    gluQuadricNormals(quadric, GLU_SMOOTH);
  }
  ~Impl() {
    if (quadric) gluDeleteQuadric(quadric);
    if (context) OSMesaDestroyContext(context);
  }
};

OsMesaRenderer::OsMesaRenderer(int width, int height)
    : impl_(std::make_unique<Impl>(width, height)) {}
OsMesaRenderer::~OsMesaRenderer() = default;
OsMesaRenderer::OsMesaRenderer(OsMesaRenderer&&) noexcept = default;
OsMesaRenderer& OsMesaRenderer::operator=(OsMesaRenderer&&) noexcept = default;

namespace {

// The camera's projection and view, and a headlight from behind its right
// shoulder plus ambient.
void SetCameraAndLight(const Scene::Camera& cam, int width, int height) {
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  const double dist = (cam.eye - cam.target).norm();
  gluPerspective(cam.fov_deg, double(width) / height, 0.01 * dist, 100 * dist);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  gluLookAt(cam.eye.x(), cam.eye.y(), cam.eye.z(), cam.target.x(),
            cam.target.y(), cam.target.z(), cam.up.x(), cam.up.y(), cam.up.z());
  const Eigen::Vector3d light =
      (cam.eye - cam.target).normalized() + 0.3 * cam.up.normalized();
  const GLfloat position[] = {float(light.x()), float(light.y()),
                              float(light.z()), 0.0f};
  const GLfloat ambient[] = {0.35f, 0.35f, 0.35f, 1},
                diffuse[] = {0.75f, 0.75f, 0.75f, 1};
  glEnable(GL_LIGHTING);
  glEnable(GL_LIGHT0);
  glLightfv(GL_LIGHT0, GL_POSITION, position);
  glLightfv(GL_LIGHT0, GL_AMBIENT, ambient);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  glEnable(GL_NORMALIZE);
  glShadeModel(GL_SMOOTH);
}

// The lit solids: meshes, capsules, spheres.
void DrawSolids(const Scene& s, GLUquadric* q) {
  for (const Scene::Mesh& mesh : s.meshes) {
    Color(mesh.color);
    glBegin(GL_TRIANGLES);
    for (const auto& f : mesh.faces)
      for (int i : f) {
        const Eigen::Vector3d& n = mesh.normals[i];
        const Eigen::Vector3d& v = mesh.vertices[i];
        glNormal3d(n.x(), n.y(), n.z());
        glVertex3d(v.x(), v.y(), v.z());
      }
    glEnd();
  }
  for (const Scene::Capsule& c : s.capsules) {
    Color(c.color);
    DrawCylinder(q, c.p0, c.p1, c.radius, c.radius);
    DrawSphere(q, c.p0, c.radius);
    DrawSphere(q, c.p1, c.radius);
  }
  for (const Scene::Sphere& sp : s.spheres) {
    Color(sp.color);
    DrawSphere(q, sp.center, sp.radius);
  }
}

// Over the scene, in this order: the lines (paths lie on or a hair inside
// surfaces, and on each other: each drawn over what came before), then the
// arrows, on a cleared depth buffer so that each still hides its own back
// (the force at the tool would otherwise be inside the tool's link, the
// surface, or under the path it came along).
void DrawOverlays(const Scene& s, GLUquadric* q) {
  glDisable(GL_LIGHTING);
  glDisable(GL_DEPTH_TEST);
  for (const Scene::Polyline& l : s.lines) {
    Color(l.color);
    glLineWidth(l.width_px);
    glBegin(GL_LINE_STRIP);
    for (const Eigen::Vector3d& p : l.points) glVertex3d(p.x(), p.y(), p.z());
    glEnd();
  }
  glEnable(GL_DEPTH_TEST);
  glEnable(GL_LIGHTING);
  glClear(GL_DEPTH_BUFFER_BIT);
  for (const Scene::Arrow& a : s.arrows) {
    Color(a.color);
    DrawArrow(q, a.base, a.vector, a.radius);
  }
}

// The RGBA buffer as an RGB image, top row first (GL's row 0 is the bottom).
Image ReadImage(const std::vector<unsigned char>& rgba, int width, int height) {
  Image img;
  img.width = width;
  img.height = height;
  img.rgb.resize(static_cast<size_t>(width) * height * 3);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      for (int c = 0; c < 3; ++c)
        img.rgb[3 * (static_cast<size_t>(y) * width + x) + c] =
            rgba[4 * (static_cast<size_t>(height - 1 - y) * width + x) + c];
  return img;
}

// Where a text's box goes: beside or above its anchor (away from the point
// it points away from), or at its corner of the image; nullopt where its
// anchor is behind the camera.
std::optional<std::pair<int, int>> PlaceText(const Scene::Text& t,
                                             const Scene::Camera& cam,
                                             int width, int height, int px,
                                             int w, int h) {
  int x = static_cast<int>(std::lround(t.corner.x() * width)),
      y = static_cast<int>(std::lround(t.corner.y() * height));
  if (!t.anchor_W) {
    if (t.corner.x() < 0) x += width - w;
    if (t.corner.y() < 0) y += height - h;
    return std::pair{x, y};
  }
  const std::optional<Eigen::Vector2d> at =
      CalcPixel(cam, width, height, *t.anchor_W);
  if (!at) return std::nullopt;
  const std::optional<Eigen::Vector2d> away =
      t.away_from_W ? CalcPixel(cam, width, height, *t.away_from_W)
                    : std::nullopt;
  const Eigen::Vector2d d =
      away ? Eigen::Vector2d(*at - *away) : Eigen::Vector2d(1, 0);
  const int gap = px / 2, ax = static_cast<int>(at->x()),
            ay = static_cast<int>(at->y());
  if (std::abs(d.x()) >= std::abs(d.y())) {  // beside, left or right
    x = d.x() >= 0 ? ax + gap : ax - gap - w;
    y = ay - h / 2;
  } else {  // above or below, centred
    x = ax - w / 2;
    y = d.y() > 0 ? ay + gap : ay - gap - h;
  }
  return std::pair{x, y};
}

// The triad's labels at a text's default size, then the scene's texts.
void DrawTexts(const Scene& s, const std::array<Eigen::Vector2d, 3>& triad_tips,
               TextOverlay* text, Image* img) {
  const int size_px = CalcTextPixels(Scene::Text{}.size, img->height);
  if (s.axes_triad) {
    const char* names[3] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k)
      text->Draw(*img, names[k],
                 static_cast<int>(triad_tips[k].x()) - size_px / 4,
                 static_cast<int>(triad_tips[k].y()) - size_px / 2, size_px,
                 {0.1f, 0.1f, 0.1f}, 0.0f);
  }
  for (const Scene::Text& t : s.texts) {
    const int px = CalcTextPixels(t.size, img->height);
    const auto [w, h] = text->CalcTextSize(t.text, px);
    if (const auto at =
            PlaceText(t, s.camera, img->width, img->height, px, w, h))
      text->Draw(*img, t.text, at->first, at->second, px, t.color);
  }
}

}  // namespace

Image OsMesaRenderer::Render(const Scene& s) {
  Impl& m = *impl_;
  if (!OSMesaMakeCurrent(m.context, m.buffer.data(), GL_UNSIGNED_BYTE, m.width,
                         m.height))
    throw std::runtime_error("OSMesaMakeCurrent failed");
  glViewport(0, 0, m.width, m.height);
  glClearColor(s.background.r, s.background.g, s.background.b, 1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  SetCameraAndLight(s.camera, m.width, m.height);
  DrawSolids(s, m.quadric);
  DrawOverlays(s, m.quadric);
  std::array<Eigen::Vector2d, 3> triad_tips;
  if (s.axes_triad)
    triad_tips = DrawTriad(m.quadric, s.camera, m.width, m.height);
  glFinish();
  Image img = ReadImage(m.buffer, m.width, m.height);
  if (s.texts.empty() && !s.axes_triad) return img;
  if (!m.text) m.text.emplace();
  DrawTexts(s, triad_tips, &*m.text, &img);
  return img;
}

void WritePng(const Image& image, const std::string& path) {
  FILE* fp = std::fopen(path.c_str(), "wb");
  if (!fp) throw std::runtime_error(path + ": cannot write");
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(fp);
    throw std::runtime_error(path + ": libpng failed");
  }
  png_init_io(png, fp);
  png_set_compression_level(png, 3);
  png_set_IHDR(png, info, image.width, image.height, 8, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y)
    png_write_row(png,
                  const_cast<png_bytep>(
                      &image.rgb[3 * static_cast<size_t>(y) * image.width]));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fclose(fp) != 0)  // the last buffer is written here
    throw std::runtime_error(path + ": write failed (disk full?)");
}

void WriteGif(const std::vector<Image>& frames, int delay_cs,
              const std::string& path) {
  if (frames.empty()) throw std::runtime_error(path + ": no frames");
  int error = 0;
  GifFileType* gif = EGifOpenFileName(path.c_str(), false, &error);
  if (!gif) throw std::runtime_error(path + ": cannot write GIF");
  // One palette for the whole animation, by giflib's median cut over every
  // frame at once, so that each colour stays what the PNGs show (a fixed
  // colour cube turned the grey plane pink).
  const int w = frames[0].width, h = frames[0].height;
  const size_t pixels = static_cast<size_t>(w) * h;
  std::vector<GifByteType> red(pixels * frames.size()), green(red.size()),
      blue(red.size()), index(red.size());
  for (size_t k = 0; k < frames.size(); ++k) {
    if (frames[k].width != w || frames[k].height != h)
      throw std::runtime_error(path + ": frames of different sizes");
    for (size_t i = 0; i < pixels; ++i) {
      red[k * pixels + i] = frames[k].rgb[3 * i];
      green[k * pixels + i] = frames[k].rgb[3 * i + 1];
      blue[k * pixels + i] = frames[k].rgb[3 * i + 2];
    }
  }
  std::vector<GifColorType> colors(256);
  int palette_size = 256;
  // giflib's quantizer keeps its sort axis in a static variable: two cases'
  // animations quantized at once (the report's pool) raced on it and gave
  // palettes that changed from run to run.
  static std::mutex quantizer;
  int quantized = GIF_ERROR;
  {
    const std::lock_guard<std::mutex> lock(quantizer);
    quantized = GifQuantizeBuffer(w, h * static_cast<unsigned>(frames.size()),
                                  &palette_size, red.data(), green.data(),
                                  blue.data(), index.data(), colors.data());
  }
  if (quantized != GIF_OK)
    throw std::runtime_error(path + ": cannot quantize the frames' colours");
  ColorMapObject* map = GifMakeMapObject(256, colors.data());
  EGifSetGifVersion(gif, true);  // GIF89a: frame delays and looping
  bool ok = EGifPutScreenDesc(gif, w, h, 8, 0, map) == GIF_OK;
  // NETSCAPE2.0 application extension: loop forever.
  const unsigned char netscape[] = "NETSCAPE2.0";
  const unsigned char loop[] = {1, 0, 0};
  ok = ok && EGifPutExtensionLeader(gif, APPLICATION_EXT_FUNC_CODE) == GIF_OK &&
       EGifPutExtensionBlock(gif, 11, netscape) == GIF_OK &&
       EGifPutExtensionBlock(gif, 3, loop) == GIF_OK &&
       EGifPutExtensionTrailer(gif) == GIF_OK;
  for (size_t k = 0; k < frames.size(); ++k) {
    if (!ok) break;
    const unsigned char gce[] = {0, static_cast<unsigned char>(delay_cs & 0xff),
                                 static_cast<unsigned char>(delay_cs >> 8), 0};
    ok = EGifPutExtension(gif, GRAPHICS_EXT_FUNC_CODE, 4, gce) == GIF_OK &&
         EGifPutImageDesc(gif, 0, 0, w, h, false, nullptr) == GIF_OK;
    for (int y = 0; ok && y < h; ++y)
      ok = EGifPutLine(gif, &index[k * pixels + static_cast<size_t>(y) * w],
                       w) == GIF_OK;
  }
  GifFreeMapObject(map);
  if (EGifCloseFile(gif, &error) != GIF_OK || !ok)
    throw std::runtime_error(path + ": GIF write failed");
  // giflib creates the file owner-only (0600); readable like the PNGs.
  std::error_code ec;
  std::filesystem::permissions(path,
                               std::filesystem::perms::owner_read |
                                   std::filesystem::perms::owner_write |
                                   std::filesystem::perms::group_read |
                                   std::filesystem::perms::others_read,
                               ec);
}

}  // namespace mfstudy::report
