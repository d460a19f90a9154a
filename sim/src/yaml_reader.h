#pragma once
// The mapping reader of the sim's YAML files (scenarios, faults): known keys only, typed values,
// every error an `Error` (an std::invalid_argument subclass) naming the source and the key path.
// Not installed.

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <initializer_list>
#include <set>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace pushgrasp::sim {

// Whether s is well-formed UTF-8 (no overlong forms, surrogates or code points past U+10FFFF)
// without control characters (C0, DEL, C1) or the characters YAML treats as line breaks or a
// byte-order mark (U+2028, U+2029, U+FEFF): text that the YAML a run folder holds (scenario.yaml,
// results.csv) writes back unchanged.
inline bool IsPrintableUtf8(const std::string& s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    int extra = 0;
    std::uint32_t cp = c;
    if (c >= 0xc2 && c <= 0xdf) {
      extra = 1, cp = c & 0x1f;
    } else if (c >= 0xe0 && c <= 0xef) {
      extra = 2, cp = c & 0x0f;
    } else if (c >= 0xf0 && c <= 0xf4) {
      extra = 3, cp = c & 0x07;
    } else if (c >= 0x80) {
      return false;
    }
    if (s.size() - i <= static_cast<std::size_t>(extra)) return false;
    for (int k = 1; k <= extra; ++k) {
      const auto b = static_cast<unsigned char>(s[i + static_cast<std::size_t>(k)]);
      if ((b & 0xc0) != 0x80) return false;
      cp = (cp << 6) | (b & 0x3f);
    }
    const std::uint32_t min_cp[] = {0, 0x80, 0x800, 0x10000};
    if (cp < min_cp[extra] || cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff)) return false;
    if (cp < 0x20 || (cp >= 0x7f && cp <= 0x9f) || cp == 0x2028 || cp == 0x2029 || cp == 0xfeff) {
      return false;
    }
    i += static_cast<std::size_t>(extra) + 1;
  }
  return true;
}

template <typename Error>
class YamlReader {
 public:
  YamlReader(const YAML::Node& node, std::string path, const std::string& source)
      : node_(node), path_(std::move(path)), source_(source) {
    if (!node_.IsMap()) Fail(path_.empty() ? "<root>" : path_, "must be a mapping");
  }

  void Keys(std::initializer_list<const char*> known) const {
    std::set<std::string> k(known.begin(), known.end());
    for (const auto& kv : node_) {
      // A key that is a list or a mapping (`? [a]: 1`) is no name.
      if (!kv.first.IsScalar()) Fail(path_.empty() ? "<root>" : path_, "a key that is not a name");
      const std::string& key = kv.first.Scalar();
      if (!k.contains(key)) {
        std::string list;
        for (const auto& s : k) list += (list.empty() ? "" : ", ") + s;
        Fail(Path(key), "unknown key (known: " + list + ")");
      }
    }
  }

  template <typename T>
  void Get(const char* key, T* out) const {
    const YAML::Node n = node_[key];
    if (!n) return;
    try {
      if constexpr (std::is_same_v<T, std::vector<double>>) {
        if (!n.IsSequence()) Fail(Path(key), "must be a list of numbers");
      } else {
        if (!n.IsScalar()) Fail(Path(key), "must be a single value");
      }
      if constexpr (std::is_same_v<T, int> || std::is_same_v<T, std::uint64_t>) {
        const std::string s = n.as<std::string>();
        if (!s.empty() && s[0] == '-' && std::is_same_v<T, std::uint64_t>)
          Fail(Path(key), "must be >= 0, got " + s);
      }
      *out = n.as<T>();
      if constexpr (std::is_same_v<T, std::string>) {
        if (!IsPrintableUtf8(*out)) Fail(Path(key), "must be printable UTF-8 text");
      }
    } catch (const YAML::Exception&) {
      Fail(Path(key), "has the wrong type");
    }
  }

  YamlReader Child(const char* key) const { return YamlReader(node_[key], Path(key), source_); }
  bool Has(const char* key) const { return static_cast<bool>(node_[key]); }
  std::string Path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  [[noreturn]] void Fail(const std::string& key, const std::string& what) const {
    throw Error(source_ + ": " + key + ": " + what);
  }

 private:
  YAML::Node node_;
  std::string path_;
  const std::string& source_;
};

}  // namespace pushgrasp::sim
