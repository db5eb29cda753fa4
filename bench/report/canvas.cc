#include "bench/report/canvas.h"

#include <numbers>

#include "core/common/check.h"
#include "core/common/output_file.h"

namespace nicobench::report {
namespace {

constexpr const char* kFontFamily = "DejaVu Sans";

void SetSource(cairo_t* cr, const Rgb& color) {
  cairo_set_source_rgb(cr, color.r, color.g, color.b);
}

}  // namespace

Canvas::Canvas(int width, int height) : width_(width), height_(height) {
  NB_THROW_UNLESS(
      width >= 16 && width <= 16384 && height >= 16 && height <= 16384,
      "figure size: expected 16..16384 pixels per side, got " << width << " x " << height);
  surface_ = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height);
  NB_DEMAND(cairo_surface_status(surface_) == CAIRO_STATUS_SUCCESS);
  cr_ = cairo_create(surface_);
  NB_DEMAND(cairo_status(cr_) == CAIRO_STATUS_SUCCESS);
  cairo_set_source_rgb(cr_, 1.0, 1.0, 1.0);
  cairo_paint(cr_);
  cairo_select_font_face(cr_, kFontFamily, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
}

Canvas::~Canvas() {
  cairo_destroy(cr_);
  cairo_surface_destroy(surface_);
}

void Canvas::FillRect(double x, double y, double w, double h, const Rgb& color) {
  SetSource(cr_, color);
  cairo_rectangle(cr_, x, y, w, h);
  cairo_fill(cr_);
}

void Canvas::StrokeRect(double x, double y, double w, double h, const Rgb& color,
                        double line_width) {
  SetSource(cr_, color);
  cairo_set_line_width(cr_, line_width);
  cairo_rectangle(cr_, x, y, w, h);
  cairo_stroke(cr_);
}

void Canvas::Line(double x0, double y0, double x1, double y1, const Rgb& color, double line_width) {
  SetSource(cr_, color);
  cairo_set_line_width(cr_, line_width);
  cairo_move_to(cr_, x0, y0);
  cairo_line_to(cr_, x1, y1);
  cairo_stroke(cr_);
}

void Canvas::FillCircle(double x, double y, double radius, const Rgb& color) {
  SetSource(cr_, color);
  cairo_new_sub_path(cr_);
  cairo_arc(cr_, x, y, radius, 0.0, 2.0 * std::numbers::pi);
  cairo_fill(cr_);
}

void Canvas::StrokeCircle(double x, double y, double radius, const Rgb& color, double line_width) {
  SetSource(cr_, color);
  cairo_set_line_width(cr_, line_width);
  cairo_new_sub_path(cr_);
  cairo_arc(cr_, x, y, radius, 0.0, 2.0 * std::numbers::pi);
  cairo_stroke(cr_);
}

void Canvas::Text(double x, double y, const std::string& text, const TextStyle& style) {
  cairo_save(cr_);
  cairo_select_font_face(cr_, kFontFamily, CAIRO_FONT_SLANT_NORMAL,
                         style.bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr_, style.size);
  cairo_text_extents_t extents;
  cairo_text_extents(cr_, text.c_str(), &extents);
  cairo_font_extents_t font;
  cairo_font_extents(cr_, &font);
  double dx = 0.0;
  if (style.h_align == HAlign::kCenter) dx = -extents.x_advance / 2.0;
  if (style.h_align == HAlign::kRight) dx = -extents.x_advance;
  // Vertical placement from the font's ascent/descent so rows of labels line up.
  double dy = 0.0;
  if (style.v_align == VAlign::kTop) dy = font.ascent;
  if (style.v_align == VAlign::kMiddle) dy = (font.ascent - font.descent) / 2.0;
  if (style.v_align == VAlign::kBottom) dy = -font.descent;
  cairo_translate(cr_, x, y);
  cairo_rotate(cr_, -style.angle_degrees * std::numbers::pi / 180.0);
  SetSource(cr_, style.color);
  cairo_move_to(cr_, dx, dy);
  cairo_show_text(cr_, text.c_str());
  cairo_restore(cr_);
}

double Canvas::TextWidth(const std::string& text, double size, bool bold) {
  cairo_save(cr_);
  cairo_select_font_face(cr_, kFontFamily, CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr_, size);
  cairo_text_extents_t extents;
  cairo_text_extents(cr_, text.c_str(), &extents);
  cairo_restore(cr_);
  return extents.x_advance;
}

void Canvas::WritePng(const std::filesystem::path& path) {
  cairo_surface_flush(surface_);
  OutputFile out(path);
  const cairo_status_t status = cairo_surface_write_to_png(surface_, out.temp_path().c_str());
  NB_THROW_UNLESS(status == CAIRO_STATUS_SUCCESS,
                  path.string() << ": cannot write PNG: " << cairo_status_to_string(status));
  out.Commit();
}

}  // namespace nicobench::report
