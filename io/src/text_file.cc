#include "pushgrasp/io/text_file.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

#include "pushgrasp/io/error.h"

namespace pushgrasp {
namespace fs = std::filesystem;

namespace {

[[noreturn]] void Fail(const fs::path& path, const std::string& what) {
  throw IoError(path.string() + ": " + what);
}

[[noreturn]] void TooLarge(const fs::path& path, std::uintmax_t max_bytes) {
  Fail(path, "larger than the limit of " + std::to_string(max_bytes) + " bytes");
}

}  // namespace

std::string ReadTextFile(const fs::path& path, std::uintmax_t max_bytes) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec && ec != std::errc::no_such_file_or_directory) Fail(path, ec.message());
  if (!fs::exists(status)) Fail(path, "no such file");
  if (fs::is_directory(status)) Fail(path, "is a directory");
  if (fs::is_regular_file(status)) {
    const std::uintmax_t size = fs::file_size(path, ec);
    if (ec) Fail(path, ec.message());
    if (size > max_bytes) TooLarge(path, max_bytes);
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, std::string("cannot be read: ") + std::strerror(errno));
  std::string text;
  char buffer[65536];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    if (text.size() + static_cast<std::uintmax_t>(in.gcount()) > max_bytes) {
      TooLarge(path, max_bytes);
    }
    text.append(buffer, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) Fail(path, "cannot be read");
  return text;
}

std::string QuoteForMessage(std::string_view text, std::size_t max_chars) {
  if (text.size() <= max_chars) return "'" + std::string(text) + "'";
  return "'" + std::string(text.substr(0, max_chars)) + "...' (" + std::to_string(text.size()) +
         " characters)";
}

}  // namespace pushgrasp
