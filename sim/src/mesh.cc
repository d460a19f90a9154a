#include "pushgrasp/sim/mesh.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "pushgrasp/io/error.h"
#include "pushgrasp/io/text_file.h"

namespace pushgrasp::sim {
namespace {

[[noreturn]] void Fail(const std::filesystem::path& path, const std::string& what) {
  throw std::runtime_error(path.string() + ": " + what);
}

int TypeSize(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32")
    return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

struct Property {
  std::string name;
  std::string type;
  bool is_list = false;
  std::string count_type;
};

struct Element {
  std::string name;
  long count = 0;
  std::vector<Property> props;
};

double ReadBinary(std::istream& in, const std::string& type, bool swap,
                  const std::filesystem::path& path) {
  unsigned char buf[8];
  const int n = TypeSize(type);
  if (n == 0) Fail(path, "unknown PLY type '" + type + "'");
  if (!in.read(reinterpret_cast<char*>(buf), n)) Fail(path, "truncated binary PLY data");
  if (swap) std::reverse(buf, buf + n);
  auto as = [&]<typename T>(T) {
    T value;
    std::memcpy(&value, buf, sizeof(T));
    return static_cast<double>(value);
  };
  if (type == "char" || type == "int8") return as(std::int8_t{});
  if (type == "uchar" || type == "uint8") return as(std::uint8_t{});
  if (type == "short" || type == "int16") return as(std::int16_t{});
  if (type == "ushort" || type == "uint16") return as(std::uint16_t{});
  if (type == "int" || type == "int32") return as(std::int32_t{});
  if (type == "uint" || type == "uint32") return as(std::uint32_t{});
  if (type == "float" || type == "float32") return as(float{});
  return as(double{});
}

// A list property's length as read: a whole number no larger than the bytes of the data (a
// mutated count would loop for billions of items).
std::uint64_t ListLength(double n, std::uint64_t bytes, const std::filesystem::path& path) {
  if (!(n >= 0) || n != std::floor(n) || n > static_cast<double>(bytes)) {
    Fail(path, "bad PLY list length " + std::to_string(n));
  }
  return static_cast<std::uint64_t>(n);
}

}  // namespace

Vertices ReadPlyVertices(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, "cannot open");
  return ReadPlyVertices(in, path);
}

Vertices ReadPlyVertices(std::istream& in, const std::filesystem::path& path) {
  std::string line;
  if (!std::getline(in, line) || line.rfind("ply", 0) != 0) Fail(path, "not a PLY file");
  std::string format;
  std::vector<Element> elements;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    if (word == "end_header") break;
    if (word == "format") {
      ls >> format;
    } else if (word == "element") {
      Element e;
      ls >> e.name >> e.count;
      if (!ls || e.count < 0) Fail(path, "bad element line '" + line + "'");
      elements.push_back(e);
    } else if (word == "property") {
      if (elements.empty()) Fail(path, "property before any element");
      Property p;
      ls >> p.type;
      if (p.type == "list") {
        p.is_list = true;
        ls >> p.count_type >> p.type;
      }
      ls >> p.name;
      if (!ls) Fail(path, "bad property line '" + line + "'");
      elements.back().props.push_back(p);
    }
  }
  if (!in) Fail(path, "header has no end_header");
  const bool ascii = format == "ascii";
  const bool little = format == "binary_little_endian";
  const bool big = format == "binary_big_endian";
  if (!ascii && !little && !big) Fail(path, "unknown PLY format '" + format + "'");
  const bool swap = (little && std::endian::native == std::endian::big) ||
                    (big && std::endian::native == std::endian::little);

  // Every count is checked against the bytes left before anything is allocated for it: a header
  // may announce billions of vertices.
  const std::istream::pos_type body = in.tellg();
  in.seekg(0, std::ios::end);
  const std::istream::pos_type end = in.tellg();
  in.seekg(body);
  if (body < 0 || end < body || !in) Fail(path, "cannot determine the size of the PLY data");
  std::uint64_t min_bytes = 0;  // of all elements, at the least
  for (const Element& e : elements) {
    std::uint64_t row = 0;  // ascii: a character and a separator a value
    for (const Property& p : e.props) {
      row += ascii ? 2 : static_cast<std::uint64_t>(TypeSize(p.is_list ? p.count_type : p.type));
    }
    min_bytes += static_cast<std::uint64_t>(e.count) * std::max<std::uint64_t>(row, 1);
    if (e.name == "vertex") break;
  }
  if (min_bytes > static_cast<std::uint64_t>(end - body)) {
    Fail(path, "truncated: the header announces more data than the file holds");
  }

  const auto left = static_cast<std::uint64_t>(end - body);  // a list holds fewer items
  Vertices out;
  bool found = false;
  for (const Element& e : elements) {
    const bool is_vertex = e.name == "vertex";
    int ix = -1, iy = -1, iz = -1;
    for (int i = 0; i < static_cast<int>(e.props.size()); ++i) {
      if (e.props[i].name == "x") ix = i;
      if (e.props[i].name == "y") iy = i;
      if (e.props[i].name == "z") iz = i;
    }
    if (is_vertex && (ix < 0 || iy < 0 || iz < 0)) Fail(path, "vertex element lacks x, y or z");
    if (is_vertex) {
      found = true;
      out.reserve(e.count);
    }
    std::vector<double> values(e.props.size());
    for (long r = 0; r < e.count; ++r) {
      if (ascii) {
        if (!std::getline(in, line)) Fail(path, "truncated ascii PLY data in " + e.name);
        std::istringstream ls(line);
        for (std::size_t i = 0; i < e.props.size(); ++i) {
          if (e.props[i].is_list) {
            double n = 0, skip = 0;
            ls >> n;
            for (std::uint64_t k = 0, len = ListLength(n, left, path); k < len; ++k) ls >> skip;
          } else {
            ls >> values[i];
          }
          if (!ls) Fail(path, "malformed ascii PLY line '" + line + "'");
        }
      } else {
        for (std::size_t i = 0; i < e.props.size(); ++i) {
          if (e.props[i].is_list) {
            const double n = ReadBinary(in, e.props[i].count_type, swap, path);
            for (std::uint64_t k = 0, len = ListLength(n, left, path); k < len; ++k) {
              ReadBinary(in, e.props[i].type, swap, path);
            }
          } else {
            values[i] = ReadBinary(in, e.props[i].type, swap, path);
          }
        }
      }
      if (is_vertex) {
        Eigen::Vector3d p(values[ix], values[iy], values[iz]);
        if (!p.allFinite()) Fail(path, "vertex " + std::to_string(r) + " is not finite");
        out.push_back(p);
      }
    }
    if (is_vertex) break;
  }
  if (!found || out.empty()) Fail(path, "no vertices");
  return out;
}

Vertices ReadObjVertices(const std::filesystem::path& path) {
  std::istringstream in;
  try {
    in.str(ReadTextFile(path, kMaxMeshFileBytes));
  } catch (const IoError& e) {
    throw std::runtime_error(e.what());
  }
  Vertices out;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.size() < 2 || line[0] != 'v' || (line[1] != ' ' && line[1] != '\t')) continue;
    std::istringstream ls(line.substr(2));
    Eigen::Vector3d p;
    if (!(ls >> p.x() >> p.y() >> p.z()) || !p.allFinite()) {
      Fail(path, "line " + std::to_string(line_no) + ": malformed vertex '" + line + "'");
    }
    out.push_back(p);
  }
  if (out.empty()) Fail(path, "no vertices");
  return out;
}

void RandomStoneParams::Validate() const {
  if (num_points < 8) throw std::invalid_argument("stone_shape.num_points must be >= 8");
  if (!(min_ratio > 0 && min_ratio <= 1))
    throw std::invalid_argument("stone_shape.min_ratio must be in (0, 1]");
  if (!(flatness > 0 && flatness <= 1))
    throw std::invalid_argument("stone_shape.flatness must be in (0, 1]");
  if (!(jitter >= 0 && jitter < 0.5))
    throw std::invalid_argument("stone_shape.jitter must be in [0, 0.5)");
}

Vertices RandomStone(Rng& rng, double size_m, const RandomStoneParams& params) {
  params.Validate();
  if (!(size_m > 0)) throw std::invalid_argument("stone size must be > 0");
  const double b = rng.Uniform(params.min_ratio, 1.0);
  const double c = rng.Uniform(params.min_ratio * params.flatness, b);
  Vertices v(params.num_points);
  for (auto& p : v) {
    Eigen::Vector3d d(rng.Normal(), rng.Normal(), rng.Normal());
    while (d.norm() < 1e-9) d = {rng.Normal(), rng.Normal(), rng.Normal()};
    d.normalize();
    const double r = 1.0 - params.jitter * rng.Uniform();
    p = {d.x() * r, d.y() * r * b, d.z() * r * c};
  }
  return Normalized(v, size_m);
}

double HorizontalRadius(const Vertices& v, const Eigen::Matrix3d& R) {
  double r = 0;
  for (const auto& p : v) r = std::max(r, (R * p).head<2>().norm());
  return r;
}

double MaxExtent(const Vertices& v) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (const auto& p : v) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return v.empty() ? 0.0 : (hi - lo).maxCoeff();
}

Vertices Normalized(const Vertices& v, double size_m) {
  if (v.size() < 4) throw std::invalid_argument("a shape needs at least 4 vertices");
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (const auto& p : v) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double extent = (hi - lo).maxCoeff();
  if (!(extent > 0) || (hi - lo).minCoeff() <= extent * 1e-6)
    throw std::invalid_argument("shape is degenerate (flat or a point)");
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  Vertices out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = (v[i] - centre) * (size_m / extent);
  return out;
}

double Radius(const Vertices& v) {
  double r = 0;
  for (const auto& p : v) r = std::max(r, p.norm());
  return r;
}

}  // namespace pushgrasp::sim
