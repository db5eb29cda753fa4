// PNG files of Images through Cairo's PNG encoder. Writes are atomic (OutputFile: a
// temporary name, renamed when complete); the bytes depend only on the pixels (Cairo
// writes no timestamp), so the same image always gives the same file.
#pragma once

#include <filesystem>
#include <string>

#include "sim/render/image.h"

namespace nicobench::render {

// The PNG encoding (8-bit RGB, no alpha) of `image`. @pre image is non-empty.
// @throws InternalError if Cairo fails.
std::string EncodePng(const Image& image);

// Writes `image` as a PNG file at `path` atomically; creates the parent directory.
// @throws InputError if the file cannot be written.
void WritePng(const Image& image, const std::filesystem::path& path);

// Reads a PNG file (any Cairo-readable PNG) into an opaque RGBA Image.
// @throws InputError naming the file if it is missing or not a PNG.
Image ReadPng(const std::filesystem::path& path);

}  // namespace nicobench::render
