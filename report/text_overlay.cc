// FreeType and fontconfig stay in this file.
#include "report/text_overlay.h"

#include <fontconfig/fontconfig.h>
#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <utility>
#include <vector>

namespace mfstudy::report {
namespace {

// The font file fontconfig chooses for "DejaVu Sans" (the font the figures'
// gnuplot uses, Debian's fonts-dejavu-core).
std::string FindFontFile() {
  FcConfig* config = FcInitLoadConfigAndFonts();
  FcPattern* pattern =
      FcNameParse(reinterpret_cast<const FcChar8*>("DejaVu Sans"));
  std::string path;
  if (config && pattern) {
    FcConfigSubstitute(config, pattern, FcMatchPattern);
    FcDefaultSubstitute(pattern);
    FcResult result;
    if (FcPattern* match = FcFontMatch(config, pattern, &result)) {
      FcChar8* file = nullptr;
      if (FcPatternGetString(match, FC_FILE, 0, &file) == FcResultMatch)
        path = reinterpret_cast<const char*>(file);
      FcPatternDestroy(match);
    }
  }
  if (pattern) FcPatternDestroy(pattern);
  if (config) FcConfigDestroy(config);
  if (path.empty())
    throw std::runtime_error(
        "fontconfig finds no font for \"DejaVu Sans\" (install "
        "fonts-dejavu-core)");
  return path;
}

// UTF-8 to code points; a malformed byte becomes U+FFFD.
std::vector<char32_t> DecodeUtf8(const std::string& s) {
  std::vector<char32_t> out;
  for (size_t i = 0; i < s.size();) {
    const auto b = static_cast<unsigned char>(s[i]);
    const int len = b < 0x80         ? 1
                    : (b >> 5) == 6  ? 2
                    : (b >> 4) == 14 ? 3
                    : (b >> 3) == 30 ? 4
                                     : 0;
    if (len == 0 || i + len > s.size()) {
      out.push_back(0xFFFD);
      ++i;
      continue;
    }
    char32_t cp = len == 1 ? b : b & (0x7F >> len);
    bool ok = true;
    for (int k = 1; k < len; ++k) {
      const auto c = static_cast<unsigned char>(s[i + k]);
      ok = ok && (c >> 6) == 2;
      cp = (cp << 6) | (c & 0x3F);
    }
    out.push_back(ok ? cp : 0xFFFD);
    i += ok ? len : 1;
  }
  return out;
}

void Blend(Image& img, int x, int y, const Rgb& c, float alpha) {
  if (x < 0 || y < 0 || x >= img.width || y >= img.height || alpha <= 0) return;
  unsigned char* p = &img.rgb[3 * (static_cast<size_t>(y) * img.width + x)];
  const float rgb[3] = {c.r, c.g, c.b};
  for (int k = 0; k < 3; ++k)
    p[k] = static_cast<unsigned char>(std::clamp(
        p[k] * (1 - alpha) + 255.0f * rgb[k] * alpha + 0.5f, 0.0f, 255.0f));
}

}  // namespace

// A rendered glyph: its coverage bitmap, where it sits from the pen on the
// baseline, and how far it moves the pen.
struct Glyph {
  int left{0}, top{0}, width{0}, rows{0}, advance{0};
  std::vector<unsigned char> coverage;
};

struct TextOverlay::Impl {
  FT_Library library{nullptr};
  FT_Face face{nullptr};
  // Frames repeat the same few strings: each glyph is rendered once per size.
  std::map<std::pair<int, char32_t>, Glyph> glyphs;
  std::map<int, std::array<int, 2>> metrics;  // size → ascender, height

  Impl() {
    const std::string file = FindFontFile();
    if (FT_Init_FreeType(&library) != 0)
      throw std::runtime_error("FreeType cannot start");
    if (FT_New_Face(library, file.c_str(), 0, &face) != 0) {
      FT_Done_FreeType(library);
      throw std::runtime_error(file + ": FreeType cannot load the font");
    }
  }
  ~Impl() {
    if (face) FT_Done_Face(face);
    if (library) FT_Done_FreeType(library);
  }
  void SetSize(int size_px) {
    if (FT_Set_Pixel_Sizes(face, 0, static_cast<FT_UInt>(size_px)))
      throw std::runtime_error("FreeType cannot size the font");
  }
  // Ascender and ascender-to-descender height at `size_px`.
  const std::array<int, 2>& Metrics(int size_px) {
    auto it = metrics.find(size_px);
    if (it == metrics.end()) {
      SetSize(size_px);
      const FT_Size_Metrics& m = face->size->metrics;
      it = metrics
               .emplace(size_px,
                        std::array<int, 2>{
                            static_cast<int>(m.ascender >> 6),
                            static_cast<int>((m.ascender - m.descender) >> 6)})
               .first;
    }
    return it->second;
  }
  const Glyph& Get(int size_px, char32_t cp) {
    auto it = glyphs.find({size_px, cp});
    if (it != glyphs.end()) return it->second;
    Glyph g;
    SetSize(size_px);
    if (FT_Load_Char(face, cp, FT_LOAD_RENDER) == 0) {
      const FT_GlyphSlot slot = face->glyph;
      const FT_Bitmap& b = slot->bitmap;
      g.left = slot->bitmap_left;
      g.top = slot->bitmap_top;
      g.width = static_cast<int>(b.width);
      g.rows = static_cast<int>(b.rows);
      g.advance = static_cast<int>(slot->advance.x >> 6);
      g.coverage.resize(static_cast<size_t>(g.width) * g.rows);
      for (int r = 0; r < g.rows; ++r)
        for (int c = 0; c < g.width; ++c)
          g.coverage[static_cast<size_t>(r) * g.width + c] =
              b.buffer[r * b.pitch + c];
    }
    return glyphs.emplace(std::pair{size_px, cp}, std::move(g)).first->second;
  }
};

TextOverlay::TextOverlay() : impl_(std::make_unique<Impl>()) {}
TextOverlay::~TextOverlay() = default;
TextOverlay::TextOverlay(TextOverlay&&) noexcept = default;
TextOverlay& TextOverlay::operator=(TextOverlay&&) noexcept = default;

std::array<int, 2> TextOverlay::CalcTextSize(const std::string& text,
                                             int size_px) {
  size_px = std::max(size_px, 4);
  int width = 0;
  for (char32_t cp : DecodeUtf8(text)) width += impl_->Get(size_px, cp).advance;
  return {width, impl_->Metrics(size_px)[1]};
}

void TextOverlay::Draw(Image& img, const std::string& text, int x, int y,
                       int size_px, const Rgb& color, float box_alpha) {
  size_px = std::max(size_px, 4);
  // Each glyph looked up once: its advance sizes the box, its bitmap is drawn.
  std::vector<const Glyph*> glyphs;
  int w = 0;
  for (char32_t cp : DecodeUtf8(text)) {
    glyphs.push_back(&impl_->Get(size_px, cp));
    w += glyphs.back()->advance;
  }
  const auto [ascender, h] = impl_->Metrics(size_px);
  if (box_alpha > 0)
    for (int yy = y - 2; yy < y + h + 2; ++yy)
      for (int xx = x - 3; xx < x + w + 3; ++xx)
        Blend(img, xx, yy, {1, 1, 1}, box_alpha);
  const int baseline = y + ascender;
  int pen = x;
  for (const Glyph* g : glyphs) {
    for (int r = 0; r < g->rows; ++r)
      for (int c = 0; c < g->width; ++c)
        Blend(img, pen + g->left + c, baseline - g->top + r, color,
              g->coverage[static_cast<size_t>(r) * g->width + c] / 255.0f);
    pen += g->advance;
  }
}

}  // namespace mfstudy::report
