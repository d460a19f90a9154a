#include "pushgrasp/io/camera_info.h"

#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "pushgrasp/io/atomic_file.h"
#include "pushgrasp/io/error.h"
#include "pushgrasp/io/text_file.h"
#include "yaml_util.h"

namespace pushgrasp {
namespace fs = std::filesystem;
using io_detail::FormatDouble;

namespace {

[[noreturn]] void Bad(const fs::path& path, const std::string& field, const std::string& what) {
  throw ConfigError(path.string() + ": '" + field + "' " + what);
}

void CheckCamera(const fs::path& path, const CameraInfo& info, bool has_size) {
  const CameraIntrinsics& k = info.intrinsics;
  auto positive = [&](const char* field, double v) {
    if (!std::isfinite(v) || v <= 0.0) {
      Bad(path, field, "must be finite and > 0, got " + FormatDouble(v));
    }
  };
  positive("fx", k.fx);
  positive("fy", k.fy);
  positive("depth_scale", info.depth_scale);
  if (!std::isfinite(k.cx)) Bad(path, "cx", "must be finite");
  if (!std::isfinite(k.cy)) Bad(path, "cy", "must be finite");
  if (info.X_WC && !info.X_WC->matrix().allFinite()) Bad(path, "X_WC", "must be finite");
  if (!has_size) return;
  if (k.width <= 0) Bad(path, "width", "must be > 0, got " + std::to_string(k.width));
  if (k.height <= 0) Bad(path, "height", "must be > 0, got " + std::to_string(k.height));
  try {
    k.Validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(path.string() + ": " + e.what());
  }
}

template <typename T>
bool Take(const fs::path& path, const YAML::Node& map, const char* key, T* out) {
  const YAML::Node node = map[key];
  if (!node) return false;
  if (!io_detail::ScalarAs(node, out)) {
    Bad(path, key,
        std::string("must be a ") + (std::is_integral_v<T> ? "whole number" : "number") + ", got " +
            (node.IsScalar() ? QuoteForMessage(node.Scalar()) : io_detail::KindName(node)));
  }
  return true;
}

template <std::size_t N>
std::array<double, N> TakeVector(const fs::path& path, const YAML::Node& node,
                                 const std::string& key) {
  if (!node.IsSequence() || node.size() != N) {
    Bad(path, key, "must be a list of " + std::to_string(N) + " numbers");
  }
  std::array<double, N> v{};
  for (std::size_t i = 0; i < N; ++i) {
    if (!io_detail::ScalarAs(node[i], &v[i]) || !std::isfinite(v[i])) {
      Bad(path, key, "element " + std::to_string(i) + " is not a finite number");
    }
  }
  return v;
}

void RejectUnknown(const fs::path& path, const YAML::Node& map,
                   std::initializer_list<const char*> known, const std::string& prefix) {
  for (const auto& kv : map) {
    // A key that is a list or a mapping (`? [a]: 1`) is no name.
    if (!kv.first.IsScalar()) {
      throw ConfigError(path.string() + ": a key that is not a name in " +
                        QuoteForMessage(prefix.empty() ? "<root>" : prefix));
    }
    const std::string& key = kv.first.Scalar();
    bool ok = false;
    for (const char* k : known) ok = ok || key == k;
    if (!ok) throw ConfigError(path.string() + ": unknown key " + QuoteForMessage(prefix + key));
  }
}

CameraInfo ReadYaml(const fs::path& path) {
  const YAML::Node root = io_detail::LoadYaml(ReadTextFile(path), path.string());
  if (!root.IsMap()) throw IoError(path.string() + ": expected a YAML map of camera fields");
  RejectUnknown(path, root, {"width", "height", "fx", "fy", "cx", "cy", "depth_scale", "X_WC"}, "");
  CameraInfo info;
  CameraIntrinsics& k = info.intrinsics;
  for (const char* key : {"fx", "fy", "cx", "cy"}) {
    if (!root[key]) Bad(path, key, "is missing");
  }
  Take(path, root, "fx", &k.fx);
  Take(path, root, "fy", &k.fy);
  Take(path, root, "cx", &k.cx);
  Take(path, root, "cy", &k.cy);
  Take(path, root, "depth_scale", &info.depth_scale);
  const bool has_width = Take(path, root, "width", &k.width);
  const bool has_height = Take(path, root, "height", &k.height);
  if (has_width != has_height) Bad(path, has_width ? "height" : "width", "is missing");
  if (const YAML::Node pose = root["X_WC"]) {
    if (!pose.IsMap()) Bad(path, "X_WC", "must be a map with translation and quaternion");
    RejectUnknown(path, pose, {"translation", "quaternion"}, "X_WC.");
    if (!pose["translation"]) Bad(path, "X_WC.translation", "is missing");
    if (!pose["quaternion"]) Bad(path, "X_WC.quaternion", "is missing");
    const auto t = TakeVector<3>(path, pose["translation"], "X_WC.translation");
    const auto q = TakeVector<4>(path, pose["quaternion"], "X_WC.quaternion");
    Eigen::Quaterniond quat(q[0], q[1], q[2], q[3]);
    if (std::abs(quat.norm() - 1.0) > 1e-3) {
      Bad(path, "X_WC.quaternion", "must have unit norm, has " + FormatDouble(quat.norm()));
    }
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = quat.normalized().toRotationMatrix();
    X.translation() = Eigen::Vector3d(t[0], t[1], t[2]);
    info.X_WC = X;
  }
  CheckCamera(path, info, has_width);
  return info;
}

// PCL grabber XML: only the <depth> block is used; a tag-level scan is all the format needs.
std::string_view Element(std::string_view text, std::string_view tag) {
  const std::string open = "<" + std::string(tag) + ">";
  const std::string close = "</" + std::string(tag) + ">";
  const std::size_t begin = text.find(open);
  if (begin == std::string_view::npos) return {};
  const std::size_t end = text.find(close, begin + open.size());
  if (end == std::string_view::npos) return {};
  return text.substr(begin + open.size(), end - begin - open.size());
}

double XmlNumber(const fs::path& path, std::string_view block, const char* tag) {
  const std::string field = std::string("depth.") + tag;
  std::string_view s = Element(block, tag);
  if (s.data() == nullptr) Bad(path, field, "is missing");
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size()) {
    Bad(path, field, "is not a number: " + QuoteForMessage(s));
  }
  return v;
}

CameraInfo ReadXml(const fs::path& path) {
  const std::string text = ReadTextFile(path);
  if (text.find('<') == std::string::npos) throw IoError(path.string() + ": not an XML file");
  const std::string_view block = Element(text, "depth");
  if (block.data() == nullptr) Bad(path, "depth", "block is missing");
  CameraInfo info;
  info.intrinsics.fx = XmlNumber(path, block, "focal_length_x");
  info.intrinsics.fy = XmlNumber(path, block, "focal_length_y");
  info.intrinsics.cx = XmlNumber(path, block, "principal_point_x");
  info.intrinsics.cy = XmlNumber(path, block, "principal_point_y");
  if (Element(block, "z_multiplication_factor").data() != nullptr) {
    info.depth_scale = XmlNumber(path, block, "z_multiplication_factor");
  }
  CheckCamera(path, info, false);
  return info;
}

}  // namespace

CameraInfo ReadCameraInfo(const fs::path& path) {
  std::string ext = path.extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".xml") return ReadXml(path);
  if (ext == ".yaml" || ext == ".yml") {
    try {
      return ReadYaml(path);
    } catch (const YAML::Exception& e) {
      throw IoError(path.string() + ": malformed camera file: " + e.msg);
    }
  }
  throw IoError(path.string() + ": unknown camera file type '" + ext +
                "' (expected .yaml, .yml or .xml)");
}

void WriteCameraInfoYaml(const fs::path& path, const CameraInfo& info) {
  const CameraIntrinsics& k = info.intrinsics;
  const bool has_size = k.width != 0 || k.height != 0;
  CheckCamera(path, info, has_size);
  std::ostringstream out;
  if (has_size) out << "width: " << k.width << "\nheight: " << k.height << "\n";
  out << "fx: " << FormatDouble(k.fx) << "\nfy: " << FormatDouble(k.fy)
      << "\ncx: " << FormatDouble(k.cx) << "\ncy: " << FormatDouble(k.cy)
      << "\ndepth_scale: " << FormatDouble(info.depth_scale) << "\n";
  if (info.X_WC) {
    const Eigen::Vector3d t = info.X_WC->translation();
    const Eigen::Quaterniond q(info.X_WC->rotation());
    out << "X_WC:\n  translation: [" << FormatDouble(t.x()) << ", " << FormatDouble(t.y()) << ", "
        << FormatDouble(t.z()) << "]\n  quaternion: [" << FormatDouble(q.w()) << ", "
        << FormatDouble(q.x()) << ", " << FormatDouble(q.y()) << ", " << FormatDouble(q.z())
        << "]\n";
  }
  WriteTextFile(path, out.str());
}

}  // namespace pushgrasp
