#pragma once
// Helpers shared by the YAML readers and writers of io (not installed).

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "pushgrasp/io/error.h"

namespace pushgrasp::io_detail {

/// Parses YAML text; a syntax error becomes IoError "<source>:<line>:<column>: <message>".
inline YAML::Node LoadYaml(const std::string& text, const std::string& source) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw IoError(source + ":" + std::to_string(e.mark.line + 1) + ":" +
                  std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw IoError(source + ": YAML error: " + e.msg);
  }
}

/// Shortest text that reads back to exactly `v`, always with a '.' or exponent (YAML float).
inline std::string FormatDouble(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  char buf[64];
  const auto end = std::to_chars(buf, buf + sizeof(buf), v).ptr;
  std::string s(buf, end);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

inline const char* KindName(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Null:
      return "nothing";
    default:
      return "a scalar";
  }
}

/// Reads a scalar as T (double, an integer type or bool); false if it is not one.
template <typename T>
bool ScalarAs(const YAML::Node& node, T* out) {
  if (!node.IsScalar()) return false;
  const std::string& s = node.Scalar();
  if constexpr (std::is_unsigned_v<T> && !std::is_same_v<T, bool>) {
    if (s.find('-') != std::string::npos) return false;
  }
  return YAML::convert<T>::decode(node, *out);
}

}  // namespace pushgrasp::io_detail
