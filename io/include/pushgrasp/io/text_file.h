#pragma once
// Bounded reads of the small text files the readers take (configs, camera files, scenarios,
// teach-in sweeps, VPG cases and their meshes), and values quoted short in error messages.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace pushgrasp {

/// The largest text file a reader accepts by default: 1 MiB (the repository's largest is 3 KB).
inline constexpr std::uintmax_t kMaxTextFileBytes = std::uintmax_t{1} << 20;

/// The largest mesh file (OBJ) a reader accepts: 64 MiB.
inline constexpr std::uintmax_t kMaxMeshFileBytes = std::uintmax_t{64} << 20;

/// Reads a whole file of at most `max_bytes`. A regular file's size is checked before anything is
/// read; anything else (a pipe, /dev/zero) is read up to the limit. Throws IoError naming the file
/// when it is missing, a directory, unreadable or larger than the limit.
std::string ReadTextFile(const std::filesystem::path& path,
                         std::uintmax_t max_bytes = kMaxTextFileBytes);

/// `text` in single quotes for an error message, cut to `max_chars` with its full length said
/// ("'xxx...' (50000000 characters)"), so a huge bad value is not echoed whole.
std::string QuoteForMessage(std::string_view text, std::size_t max_chars = 60);

}  // namespace pushgrasp
