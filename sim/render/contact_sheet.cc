#include "sim/render/contact_sheet.h"

#include <cairo.h>

#include <algorithm>

#include "core/common/check.h"

namespace nicobench::render {
namespace {

// Draws `text` with its baseline at y, horizontally centred on cx, shrunk to fit max_width.
void DrawCentredText(cairo_t* cr, const std::string& text, double cx, double y, double size,
                     double max_width) {
  cairo_set_font_size(cr, size);
  cairo_text_extents_t extents;
  cairo_text_extents(cr, text.c_str(), &extents);
  if (extents.x_advance > max_width && extents.x_advance > 0.0) {
    cairo_set_font_size(cr, size * max_width / extents.x_advance);
    cairo_text_extents(cr, text.c_str(), &extents);
  }
  cairo_move_to(cr, cx - 0.5 * extents.x_advance, y);
  cairo_show_text(cr, text.c_str());
}

}  // namespace

ContactSheetLayout LayoutContactSheet(int panel_count, int panel_width, int panel_height,
                                      const ContactSheetOptions& options) {
  NB_THROW_UNLESS(panel_count >= 1,
                  "contact sheet: panels: expected at least 1, got " << panel_count);
  NB_THROW_UNLESS(
      panel_width >= 1 && panel_height >= 1,
      "contact sheet: panel size: expected >= 1x1, got " << panel_width << "x" << panel_height);
  NB_THROW_UNLESS(options.columns >= 0 && options.margin >= 0 && options.label_height >= 0 &&
                      options.title_height >= 0,
                  "contact sheet: columns, margin, label and title heights: expected >= 0");
  ContactSheetLayout layout;
  layout.columns =
      options.columns > 0 ? std::min(options.columns, panel_count) : std::min(panel_count, 4);
  layout.rows = (panel_count + layout.columns - 1) / layout.columns;
  const int cell_width = panel_width + options.margin;
  const int cell_height = panel_height + options.label_height + options.margin;
  const int top = options.title.empty() ? options.margin : options.title_height;
  layout.width = options.margin + layout.columns * cell_width;
  layout.height = top + layout.rows * cell_height;
  for (int i = 0; i < panel_count; ++i) {
    const int column = i % layout.columns;
    const int row = i / layout.columns;
    layout.panels.push_back(
        {options.margin + column * cell_width, top + row * cell_height, panel_width, panel_height});
  }
  return layout;
}

Image ComposeContactSheet(const std::vector<ContactSheetPanel>& panels,
                          const ContactSheetOptions& options) {
  NB_THROW_UNLESS(!panels.empty(), "contact sheet: panels: expected at least 1, got 0");
  const int panel_width = panels.front().image.width;
  const int panel_height = panels.front().image.height;
  for (std::size_t i = 0; i < panels.size(); ++i) {
    NB_THROW_UNLESS(panels[i].image.width == panel_width && panels[i].image.height == panel_height,
                    "contact sheet: panel " << i << ": expected " << panel_width << "x"
                                            << panel_height << ", got " << panels[i].image.width
                                            << "x" << panels[i].image.height);
  }
  const ContactSheetLayout layout =
      LayoutContactSheet(static_cast<int>(panels.size()), panel_width, panel_height, options);

  cairo_surface_t* surface =
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, layout.width, layout.height);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
  cairo_paint(cr);
  cairo_surface_flush(surface);

  // Panels: copy pixels straight into the surface (no resampling).
  unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const PanelRect& rect = layout.panels[i];
    const Image& image = panels[i].image;
    for (int y = 0; y < rect.height; ++y) {
      auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(rect.y + y) *
                                                              stride) +
                  rect.x;
      const std::uint8_t* src = image.rgba.data() + static_cast<std::size_t>(y) * image.width * 4;
      for (int x = 0; x < rect.width; ++x, src += 4) {
        row[x] =
            (std::uint32_t{src[0]} << 16) | (std::uint32_t{src[1]} << 8) | std::uint32_t{src[2]};
      }
    }
  }
  cairo_surface_mark_dirty(surface);

  // Thin frames, labels and title.
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_line_width(cr, 1.0);
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const PanelRect& rect = layout.panels[i];
    cairo_set_source_rgb(cr, 0.55, 0.55, 0.58);
    cairo_rectangle(cr, rect.x - 0.5, rect.y - 0.5, rect.width + 1.0, rect.height + 1.0);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.12);
    DrawCentredText(cr, panels[i].label, rect.x + 0.5 * rect.width,
                    rect.y + rect.height + 0.72 * options.label_height, options.label_font_size,
                    rect.width);
  }
  if (!options.title.empty()) {
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
    cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
    cairo_set_font_size(cr, options.title_font_size);
    cairo_move_to(cr, options.margin, 0.7 * options.title_height);
    cairo_show_text(cr, options.title.c_str());
  }
  cairo_destroy(cr);
  cairo_surface_flush(surface);

  Image sheet(layout.width, layout.height);
  for (int y = 0; y < layout.height; ++y) {
    const auto* row =
        reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < layout.width; ++x) {
      std::uint8_t* dst = sheet.rgba.data() + (static_cast<std::size_t>(y) * layout.width + x) * 4;
      dst[0] = static_cast<std::uint8_t>(row[x] >> 16);
      dst[1] = static_cast<std::uint8_t>(row[x] >> 8);
      dst[2] = static_cast<std::uint8_t>(row[x]);
    }
  }
  cairo_surface_destroy(surface);
  return sheet;
}

}  // namespace nicobench::render
