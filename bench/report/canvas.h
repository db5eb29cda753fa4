// A white Cairo image surface with the few drawing primitives the figures need, and an
// atomic PNG writer. Coordinates are pixels, origin at the top left, y down.
#pragma once

#include <cairo.h>

#include <filesystem>
#include <string>

#include "bench/report/palette.h"

namespace nicobench::report {

enum class HAlign { kLeft, kCenter, kRight };
enum class VAlign { kTop, kMiddle, kBaseline, kBottom };

struct TextStyle {
  double size = 12.0;  // font size in pixels
  bool bold = false;
  HAlign h_align = HAlign::kLeft;
  VAlign v_align = VAlign::kBaseline;
  double angle_degrees = 0.0;  // counter-clockwise rotation about the anchor
  Rgb color{0.0, 0.0, 0.0};
};

class Canvas {
 public:
  // A width x height ARGB surface filled white, with the sans font selected.
  // @throws InputError unless 16 <= width, height <= 16384.
  Canvas(int width, int height);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }
  cairo_t* cr() { return cr_; }

  void FillRect(double x, double y, double w, double h, const Rgb& color);
  void StrokeRect(double x, double y, double w, double h, const Rgb& color, double line_width);
  void Line(double x0, double y0, double x1, double y1, const Rgb& color, double line_width);
  void FillCircle(double x, double y, double radius, const Rgb& color);
  void StrokeCircle(double x, double y, double radius, const Rgb& color, double line_width);

  // Draws `text` anchored at (x, y) as `style` says.
  void Text(double x, double y, const std::string& text, const TextStyle& style);
  // Advance width of `text` in pixels at `size`.
  double TextWidth(const std::string& text, double size, bool bold = false);

  // Writes the surface as PNG through a temporary file renamed onto `path`.
  // @throws InputError if the file cannot be written.
  void WritePng(const std::filesystem::path& path);

 private:
  int width_;
  int height_;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
};

}  // namespace nicobench::report
