#pragma once
#include <stdexcept>
#include <string>

namespace pushgrasp {

/// A file could not be read or written, or its content is malformed. The message names the file.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A configuration value is unknown, of the wrong type or out of range. The message names the key.
class ConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace pushgrasp
