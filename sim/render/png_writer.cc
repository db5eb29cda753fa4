#include "sim/render/png_writer.h"

#include <cairo.h>

#include <cstring>

#include "core/common/check.h"
#include "core/common/output_file.h"

namespace nicobench::render {
namespace {

// Copies an RGBA image into a new Cairo RGB24 surface (32-bit 0x00RRGGBB pixels).
cairo_surface_t* ToSurface(const Image& image) {
  NB_DEMAND(image.width > 0 && image.height > 0);
  NB_DEMAND(image.rgba.size() == static_cast<std::size_t>(image.width) * image.height * 4);
  cairo_surface_t* surface =
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, image.width, image.height);
  if (cairo_surface_status(surface) != CAIRO_STATUS_SUCCESS) {
    throw InternalError(std::string("png: cannot create a Cairo surface: ") +
                        cairo_status_to_string(cairo_surface_status(surface)));
  }
  cairo_surface_flush(surface);
  unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  for (int y = 0; y < image.height; ++y) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    const std::uint8_t* src = image.rgba.data() + static_cast<std::size_t>(y) * image.width * 4;
    for (int x = 0; x < image.width; ++x, src += 4) {
      row[x] = (std::uint32_t{src[0]} << 16) | (std::uint32_t{src[1]} << 8) | std::uint32_t{src[2]};
    }
  }
  cairo_surface_mark_dirty(surface);
  return surface;
}

cairo_status_t AppendToString(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

std::string EncodePng(const Image& image) {
  cairo_surface_t* surface = ToSurface(image);
  std::string bytes;
  const cairo_status_t status = cairo_surface_write_to_png_stream(surface, AppendToString, &bytes);
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS) {
    throw InternalError(std::string("png: encoding failed: ") + cairo_status_to_string(status));
  }
  return bytes;
}

void WritePng(const Image& image, const std::filesystem::path& path) {
  WriteFileAtomically(path, EncodePng(image));
}

Image ReadPng(const std::filesystem::path& path) {
  NB_THROW_UNLESS(std::filesystem::is_regular_file(path),
                  path.string() << ": expected a PNG file, got no such file");
  cairo_surface_t* surface = cairo_image_surface_create_from_png(path.c_str());
  const cairo_status_t status = cairo_surface_status(surface);
  if (status != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(surface);
    NB_THROW_UNLESS(false, path.string() << ": expected a PNG file, got unreadable data ("
                                         << cairo_status_to_string(status) << ")");
  }
  cairo_surface_flush(surface);
  const cairo_format_t format = cairo_image_surface_get_format(surface);
  const int width = cairo_image_surface_get_width(surface);
  const int height = cairo_image_surface_get_height(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  const unsigned char* data = cairo_image_surface_get_data(surface);
  Image image(width, height);
  const bool rgb = format == CAIRO_FORMAT_RGB24 || format == CAIRO_FORMAT_ARGB32;
  for (int y = 0; y < height && rgb; ++y) {
    const auto* row =
        reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < width; ++x) {
      const std::uint32_t p = row[x];
      std::uint8_t* dst = image.rgba.data() + (static_cast<std::size_t>(y) * width + x) * 4;
      dst[0] = static_cast<std::uint8_t>(p >> 16);
      dst[1] = static_cast<std::uint8_t>(p >> 8);
      dst[2] = static_cast<std::uint8_t>(p);
      dst[3] = 255;
    }
  }
  cairo_surface_destroy(surface);
  NB_THROW_UNLESS(rgb, path.string() << ": expected an RGB or RGBA PNG, got another pixel format");
  return image;
}

}  // namespace nicobench::render
