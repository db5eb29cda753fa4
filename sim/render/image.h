// An 8-bit RGBA image in memory, top row first (the order PNG and Cairo use).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/common/check.h"

namespace nicobench::render {

struct Image {
  int width = 0;
  int height = 0;
  // width * height * 4 bytes: R, G, B, A per pixel, row y = 0 at the top.
  std::vector<std::uint8_t> rgba;

  Image() = default;
  // A width x height image filled with one opaque colour. @pre width, height >= 0.
  Image(int w, int h, std::array<std::uint8_t, 3> fill = {0, 0, 0})
      : width(w), height(h), rgba(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4) {
    NB_DEMAND(w >= 0 && h >= 0);
    for (std::size_t i = 0; i < rgba.size(); i += 4) {
      rgba[i] = fill[0];
      rgba[i + 1] = fill[1];
      rgba[i + 2] = fill[2];
      rgba[i + 3] = 255;
    }
  }

  // The R, G, B of pixel (x, y). @pre 0 <= x < width, 0 <= y < height.
  std::array<std::uint8_t, 3> At(int x, int y) const {
    NB_DEMAND(x >= 0 && x < width && y >= 0 && y < height);
    const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + x) * 4;
    return {rgba[i], rgba[i + 1], rgba[i + 2]};
  }

  bool operator==(const Image&) const = default;
};

}  // namespace nicobench::render
