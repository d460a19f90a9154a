#pragma once
// Images in and out: 16-bit depth PNG/TIFF in millimetres (0 = invalid), 16-bit label PNG and
// 8-bit RGB PNG. Every writer is atomic: it writes a temporary file and renames it.

#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

#include "pushgrasp/core/types.h"

namespace pushgrasp {

/// An 8-bit RGB image, row-major, 3 bytes a pixel.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;
};

/// Reads a single-channel 16-bit PNG or TIFF depth image (by extension or signature) and converts
/// it to metres with `depth_scale` metres per unit (0.001 for millimetres); 0 stays 0 (invalid).
/// Throws IoError naming the file for missing, corrupt or non-16-bit-grey images, and
/// std::invalid_argument for a depth_scale that is not finite and > 0. libpng and libtiff print
/// nothing: their messages become the IoError's.
DepthImage ReadDepthImage(const std::filesystem::path& path, double depth_scale = 0.001);

/// Writes depth as a 16-bit PNG in millimetres (rounded; invalid and out-of-range → 0).
void WriteDepthPng(const std::filesystem::path& path, const DepthImage& depth);

/// Writes a 16-bit single-channel PNG (labels). values.size() must be width * height.
void WritePng16(const std::filesystem::path& path, int width, int height,
                std::span<const std::uint16_t> values);

/// Reads a 16-bit single-channel PNG (labels).
std::vector<std::uint16_t> ReadPng16(const std::filesystem::path& path, int* width, int* height);

/// Writes an 8-bit RGB PNG.
void WritePngRgb(const std::filesystem::path& path, const RgbImage& image);

/// Reads an 8-bit RGB or RGBA PNG into RGB.
RgbImage ReadPngRgb(const std::filesystem::path& path);

}  // namespace pushgrasp
