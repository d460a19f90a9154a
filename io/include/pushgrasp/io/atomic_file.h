#pragma once
#include <filesystem>
#include <functional>
#include <string_view>

namespace pushgrasp {

/// Writes a file atomically: `write` fills a temporary file beside `path`, which is then renamed
/// onto it. If `write` throws or the rename fails, the temporary file is removed, `path` is left as
/// it was, and IoError (or the exception from `write`) propagates.
void WriteFileAtomically(const std::filesystem::path& path,
                         const std::function<void(const std::filesystem::path& tmp)>& write);

/// Convenience: atomically writes `content` to `path`.
void WriteTextFile(const std::filesystem::path& path, std::string_view content);

}  // namespace pushgrasp
