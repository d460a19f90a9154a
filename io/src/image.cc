#include "pushgrasp/io/image.h"

#include <png.h>
#include <tiffio.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <csetjmp>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "pushgrasp/io/atomic_file.h"
#include "pushgrasp/io/error.h"

namespace pushgrasp {
namespace fs = std::filesystem;

namespace {

[[noreturn]] void Fail(const fs::path& path, const std::string& what) {
  throw IoError(path.string() + ": " + what);
}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

File OpenOrFail(const fs::path& path, const char* mode) {
  File f(std::fopen(path.c_str(), mode));
  if (!f) Fail(path, std::string("cannot open: ") + std::strerror(errno));
  return f;
}

// libpng reports errors through longjmp; the message is kept here and thrown once back in C++.
struct PngMessage {
  char text[256] = "";
};

void PngError(png_structp png, png_const_charp msg) {
  auto* m = static_cast<PngMessage*>(png_get_error_ptr(png));
  std::snprintf(m->text, sizeof(m->text), "%s", msg);
  png_longjmp(png, 1);
}
void PngWarning(png_structp, png_const_charp) {}

constexpr std::size_t kMaxImageBytes = std::size_t{1} << 30;

struct PngRaw {
  png_uint_32 width = 0;
  png_uint_32 height = 0;
  int bit_depth = 0;
  int color_type = 0;
  std::vector<std::uint8_t> pixels;  // rows as stored (16-bit samples big-endian)
  std::vector<png_bytep> rows;
};

// Only trivially destructible locals live here, so longjmp out of libpng is safe.
bool ReadPngRaw(std::FILE* f, PngRaw* raw, PngMessage* msg) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, msg, PngError, PngWarning);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_init_io(png, f);
  png_set_user_limits(png, 1u << 16, 1u << 16);
  png_read_info(png, info);
  png_get_IHDR(png, info, &raw->width, &raw->height, &raw->bit_depth, &raw->color_type, nullptr,
               nullptr, nullptr);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  const std::size_t stride = png_get_rowbytes(png, info);
  if (stride * raw->height > kMaxImageBytes) png_error(png, "image too large");
  raw->pixels.resize(stride * raw->height);
  raw->rows.resize(raw->height);
  for (png_uint_32 y = 0; y < raw->height; ++y) raw->rows[y] = raw->pixels.data() + y * stride;
  png_read_image(png, raw->rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

PngRaw ReadPng(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) Fail(path, "no such file");
  File f = OpenOrFail(path, "rb");
  png_byte signature[8] = {};
  if (std::fread(signature, 1, 8, f.get()) != 8 || png_sig_cmp(signature, 0, 8) != 0) {
    Fail(path, "not a PNG file");
  }
  std::rewind(f.get());
  PngRaw raw;
  PngMessage msg;
  if (!ReadPngRaw(f.get(), &raw, &msg)) Fail(path, std::string("corrupt PNG: ") + msg.text);
  return raw;
}

std::string DescribePng(const PngRaw& raw) {
  const char* kind = "unknown";
  switch (raw.color_type) {
    case PNG_COLOR_TYPE_GRAY:
      kind = "grey";
      break;
    case PNG_COLOR_TYPE_GRAY_ALPHA:
      kind = "grey+alpha";
      break;
    case PNG_COLOR_TYPE_RGB:
      kind = "RGB";
      break;
    case PNG_COLOR_TYPE_RGB_ALPHA:
      kind = "RGBA";
      break;
    case PNG_COLOR_TYPE_PALETTE:
      kind = "palette";
      break;
  }
  return std::to_string(raw.bit_depth) + "-bit " + kind;
}

bool WritePngRaw(std::FILE* f, png_uint_32 width, png_uint_32 height, int bit_depth, int color_type,
                 png_bytepp rows, PngMessage* msg) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, msg, PngError, PngWarning);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, f);
  png_set_compression_level(png, 3);
  png_set_IHDR(png, info, width, height, bit_depth, color_type, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

// `pixels` holds rows of width * channels samples of bit_depth bits (16-bit big-endian).
void WritePng(const fs::path& path, int width, int height, int bit_depth, int color_type,
              int channels, std::vector<std::uint8_t>& pixels) {
  const std::size_t stride = std::size_t(width) * channels * (bit_depth / 8);
  std::vector<png_bytep> rows(height);
  for (int y = 0; y < height; ++y) rows[y] = pixels.data() + y * stride;
  WriteFileAtomically(path, [&](const fs::path& tmp) {
    File f = OpenOrFail(tmp, "wb");
    PngMessage msg;
    if (!WritePngRaw(f.get(), width, height, bit_depth, color_type, rows.data(), &msg)) {
      Fail(path, std::string("PNG write failed: ") + msg.text);
    }
    if (std::fflush(f.get()) != 0 || std::ferror(f.get())) Fail(path, "write failed");
  });
}

void CheckSize(const fs::path& path, int width, int height, std::size_t n) {
  if (width <= 0 || height <= 0 || std::size_t(width) * std::size_t(height) != n) {
    Fail(path, "cannot write " + std::to_string(n) + " values as a " + std::to_string(width) + "x" +
                   std::to_string(height) + " image");
  }
}

std::vector<std::uint16_t> ReadGrey16Png(const fs::path& path, int* width, int* height) {
  const PngRaw raw = ReadPng(path);
  if (raw.color_type != PNG_COLOR_TYPE_GRAY || raw.bit_depth != 16) {
    Fail(path, "is a " + DescribePng(raw) + " PNG, expected 16-bit single-channel grey");
  }
  std::vector<std::uint16_t> values(std::size_t(raw.width) * raw.height);
  for (std::size_t i = 0; i < values.size(); ++i) {
    values[i] = static_cast<std::uint16_t>(raw.pixels[2 * i] << 8 | raw.pixels[2 * i + 1]);
  }
  *width = static_cast<int>(raw.width);
  *height = static_cast<int>(raw.height);
  return values;
}

// libtiff: per-handle error and warning handlers, so nothing is printed and the message is thrown.
int TiffError(TIFF*, void* user, const char* module, const char* fmt, va_list ap) {
  auto* m = static_cast<std::string*>(user);
  char text[256];
  std::vsnprintf(text, sizeof(text), fmt, ap);
  if (m->empty()) *m = std::string(module != nullptr ? module : "libtiff") + ": " + text;
  return 1;
}
int TiffWarning(TIFF*, void*, const char*, const char*, va_list) { return 1; }

struct TiffCloser {
  void operator()(TIFF* t) const { TIFFClose(t); }
};

std::vector<std::uint16_t> ReadGrey16Tiff(const fs::path& path, int* width, int* height) {
  std::error_code ec;
  if (!fs::exists(path, ec)) Fail(path, "no such file");
  std::string error;
  TIFFOpenOptions* options = TIFFOpenOptionsAlloc();
  TIFFOpenOptionsSetErrorHandlerExtR(options, TiffError, &error);
  TIFFOpenOptionsSetWarningHandlerExtR(options, TiffWarning, nullptr);
  std::unique_ptr<TIFF, TiffCloser> tif(TIFFOpenExt(path.c_str(), "r", options));
  TIFFOpenOptionsFree(options);
  if (!tif) Fail(path, "not a readable TIFF file" + (error.empty() ? "" : " (" + error + ")"));

  std::uint32_t w = 0, h = 0;
  std::uint16_t bits = 0, samples = 1, format = SAMPLEFORMAT_UINT, photometric = 0;
  TIFFGetField(tif.get(), TIFFTAG_IMAGEWIDTH, &w);
  TIFFGetField(tif.get(), TIFFTAG_IMAGELENGTH, &h);
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_BITSPERSAMPLE, &bits);
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_SAMPLESPERPIXEL, &samples);
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_SAMPLEFORMAT, &format);
  TIFFGetField(tif.get(), TIFFTAG_PHOTOMETRIC, &photometric);
  if (bits != 16 || samples != 1 || format != SAMPLEFORMAT_UINT ||
      photometric == PHOTOMETRIC_PALETTE) {
    Fail(path, "is a " + std::to_string(samples) + "-channel " + std::to_string(bits) +
                   "-bit TIFF (sample format " + std::to_string(format) +
                   "), expected 16-bit unsigned single-channel");
  }
  if (w == 0 || h == 0 || w > (1u << 16) || h > (1u << 16) ||
      2 * std::size_t{w} * h > kMaxImageBytes) {
    Fail(path, "bad TIFF size " + std::to_string(w) + "x" + std::to_string(h));
  }
  std::vector<std::uint16_t> values(std::size_t(w) * h);
  if (TIFFIsTiled(tif.get())) {
    std::uint32_t tw = 0, th = 0;
    TIFFGetField(tif.get(), TIFFTAG_TILEWIDTH, &tw);
    TIFFGetField(tif.get(), TIFFTAG_TILELENGTH, &th);
    if (tw == 0 || th == 0 || 2 * std::size_t{tw} * th > kMaxImageBytes) {
      Fail(path, "bad TIFF tile size " + std::to_string(tw) + "x" + std::to_string(th));
    }
    std::vector<std::uint16_t> tile(std::size_t(tw) * th);
    for (std::uint32_t y0 = 0; y0 < h; y0 += th) {
      for (std::uint32_t x0 = 0; x0 < w; x0 += tw) {
        if (TIFFReadTile(tif.get(), tile.data(), x0, y0, 0, 0) < 0) {
          Fail(path, "corrupt TIFF tile: " + error);
        }
        for (std::uint32_t y = y0; y < std::min(h, y0 + th); ++y) {
          for (std::uint32_t x = x0; x < std::min(w, x0 + tw); ++x) {
            values[std::size_t(y) * w + x] = tile[std::size_t(y - y0) * tw + (x - x0)];
          }
        }
      }
    }
  } else {
    for (std::uint32_t y = 0; y < h; ++y) {
      if (TIFFReadScanline(tif.get(), values.data() + std::size_t(y) * w, y) < 0) {
        Fail(path, "corrupt TIFF at row " + std::to_string(y) + ": " + error);
      }
    }
  }
  if (!error.empty()) Fail(path, "corrupt TIFF: " + error);
  if (photometric == PHOTOMETRIC_MINISWHITE) {
    for (auto& v : values) v = static_cast<std::uint16_t>(0xFFFF - v);
  }
  *width = static_cast<int>(w);
  *height = static_cast<int>(h);
  return values;
}

bool HasTiffSignature(const fs::path& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return false;
  unsigned char s[4] = {};
  const bool ok = std::fread(s, 1, 4, f) == 4 &&
                  ((s[0] == 'I' && s[1] == 'I' && (s[2] == 42 || s[2] == 43) && s[3] == 0) ||
                   (s[0] == 'M' && s[1] == 'M' && s[2] == 0 && (s[3] == 42 || s[3] == 43)));
  std::fclose(f);
  return ok;
}

}  // namespace

DepthImage ReadDepthImage(const fs::path& path, double depth_scale) {
  if (!(depth_scale > 0.0) || !std::isfinite(depth_scale)) {
    throw std::invalid_argument(path.string() + ": depth_scale must be finite and > 0, got " +
                                std::to_string(depth_scale));
  }
  std::string ext = path.extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const bool tiff = ext == ".tif" || ext == ".tiff" || (ext != ".png" && HasTiffSignature(path));
  DepthImage depth;
  const std::vector<std::uint16_t> raw = tiff ? ReadGrey16Tiff(path, &depth.width, &depth.height)
                                              : ReadGrey16Png(path, &depth.width, &depth.height);
  depth.depth_m.resize(raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) {
    depth.depth_m[i] = static_cast<float>(raw[i] * depth_scale);
  }
  return depth;
}

void WriteDepthPng(const fs::path& path, const DepthImage& depth) {
  CheckSize(path, depth.width, depth.height, depth.depth_m.size());
  std::vector<std::uint8_t> pixels(2 * depth.depth_m.size());
  for (std::size_t i = 0; i < depth.depth_m.size(); ++i) {
    const float z = depth.depth_m[i];
    const double mm = IsValidDepth(z) ? std::round(double{z} * 1000.0) : 0.0;
    const auto v = static_cast<std::uint16_t>(mm <= 65535.0 ? mm : 0.0);
    pixels[2 * i] = static_cast<std::uint8_t>(v >> 8);
    pixels[2 * i + 1] = static_cast<std::uint8_t>(v & 0xFF);
  }
  WritePng(path, depth.width, depth.height, 16, PNG_COLOR_TYPE_GRAY, 1, pixels);
}

void WritePng16(const fs::path& path, int width, int height,
                std::span<const std::uint16_t> values) {
  CheckSize(path, width, height, values.size());
  std::vector<std::uint8_t> pixels(2 * values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    pixels[2 * i] = static_cast<std::uint8_t>(values[i] >> 8);
    pixels[2 * i + 1] = static_cast<std::uint8_t>(values[i] & 0xFF);
  }
  WritePng(path, width, height, 16, PNG_COLOR_TYPE_GRAY, 1, pixels);
}

std::vector<std::uint16_t> ReadPng16(const fs::path& path, int* width, int* height) {
  int w = 0, h = 0;
  std::vector<std::uint16_t> values = ReadGrey16Png(path, &w, &h);
  if (width != nullptr) *width = w;
  if (height != nullptr) *height = h;
  return values;
}

void WritePngRgb(const fs::path& path, const RgbImage& image) {
  if (image.rgb.size() % 3 != 0) Fail(path, "RGB data size is not a multiple of 3");
  CheckSize(path, image.width, image.height, image.rgb.size() / 3);
  std::vector<std::uint8_t> pixels = image.rgb;
  WritePng(path, image.width, image.height, 8, PNG_COLOR_TYPE_RGB, 3, pixels);
}

RgbImage ReadPngRgb(const fs::path& path) {
  const PngRaw raw = ReadPng(path);
  if (raw.bit_depth != 8 ||
      (raw.color_type != PNG_COLOR_TYPE_RGB && raw.color_type != PNG_COLOR_TYPE_RGB_ALPHA)) {
    Fail(path, "is a " + DescribePng(raw) + " PNG, expected 8-bit RGB or RGBA");
  }
  const int channels = raw.color_type == PNG_COLOR_TYPE_RGB ? 3 : 4;
  RgbImage image;
  image.width = static_cast<int>(raw.width);
  image.height = static_cast<int>(raw.height);
  image.rgb.resize(std::size_t(image.width) * image.height * 3);
  for (std::size_t i = 0; i < std::size_t(image.width) * image.height; ++i) {
    std::memcpy(&image.rgb[3 * i], &raw.pixels[channels * i], 3);
  }
  return image;
}

}  // namespace pushgrasp
