#pragma once
// 8-bit RGB images, PNG files, and the text and frames drawn over rendered frames.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace ihm::render {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};

// Row 0 is the top row; pixels are packed r, g, b.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;

  RgbImage() = default;
  RgbImage(int w, int h, Rgb fill = {});
  Rgb At(int x, int y) const;
  void Set(int x, int y, Rgb c);
};

// Throws InputError naming the file when it cannot be read or written.
RgbImage ReadPng(const std::filesystem::path& file);
void WritePng(const RgbImage& image, const std::filesystem::path& file);

// Text in a 5×7 pixel font scaled by `scale`, top-left corner at (x, y), on a dark box so it reads
// on any background. Lower case is drawn as upper case; characters without a glyph as '?'.
void DrawLabel(RgbImage* image, int x, int y, const std::string& text, Rgb colour, int scale = 2);
// Width in pixels DrawLabel would use.
int LabelWidth(const std::string& text, int scale = 2);
// A frame `thickness` pixels wide along the image's edges.
void DrawBorder(RgbImage* image, Rgb colour, int thickness);
// Copies `tile` into `image` with its top-left corner at (x, y), clipped.
void Blit(const RgbImage& tile, int x, int y, RgbImage* image);

}  // namespace ihm::render
