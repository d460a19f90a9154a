#pragma once
// Shared by the fuzz targets: the input written to a file (most readers take a path), and the
// check that a reader fails only with the errors it documents (each maps to an exit code of the
// README's table). Any other exception aborts, which libFuzzer reports as a crash.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <string_view>
#include <typeinfo>

namespace pushgrasp::fuzz {

/// Writes the input to this process's scratch file named `name` (its extension picks the format)
/// in a private temporary folder, removed at exit, and returns its path.
std::filesystem::path InputFile(const std::uint8_t* data, std::size_t size,
                                const std::string& name);

/// The input as text.
inline std::string InputText(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

[[noreturn]] inline void Finding(const std::string& what) {
  std::fprintf(stderr, "fuzz finding: %s\n", what.c_str());
  std::abort();
}

/// Runs read(); returns true when it returned, false when it threw one of Allowed. Any other
/// exception, or an allowed one whose message does not contain `must_name` (the file the message
/// has to name; empty: no check), is a finding.
template <typename... Allowed, typename F>
bool ReadExpecting(F&& read, std::string_view must_name = {}) {
  try {
    read();
    return true;
  } catch (const std::exception& e) {
    if (!(... || (dynamic_cast<const Allowed*>(&e) != nullptr))) {
      Finding(std::string("undocumented exception ") + typeid(e).name() + ": " + e.what());
    }
    if (std::string_view(e.what()).find(must_name) == std::string_view::npos) {
      Finding("the error does not name " + std::string(must_name) + ": " + e.what());
    }
    return false;
  }
}

}  // namespace pushgrasp::fuzz
