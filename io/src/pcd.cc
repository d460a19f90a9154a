#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/exceptions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>
#include <string>

#include "pcd_module.h"
#include "pushgrasp/core/point_range.h"
#include "pushgrasp/io/atomic_file.h"
#include "pushgrasp/io/error.h"

namespace pushgrasp::pcd_module {
namespace fs = std::filesystem;

namespace {

void SilencePcl() {
  static std::once_flag once;
  std::call_once(once, [] { pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS); });
}

[[noreturn]] void Fail(const fs::path& path, const std::string& what) {
  throw IoError(path.string() + ": " + what);
}

template <typename T>
float Load(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return static_cast<float>(v);
}

float LoadScalar(const std::uint8_t* p, std::uint8_t datatype) {
  using F = pcl::PCLPointField;
  switch (datatype) {
    case F::INT8:
      return Load<std::int8_t>(p);
    case F::UINT8:
      return Load<std::uint8_t>(p);
    case F::INT16:
      return Load<std::int16_t>(p);
    case F::UINT16:
      return Load<std::uint16_t>(p);
    case F::INT32:
      return Load<std::int32_t>(p);
    case F::UINT32:
      return Load<std::uint32_t>(p);
    case F::FLOAT64:
      return Load<double>(p);
    default:
      return Load<float>(p);
  }
}

std::size_t ScalarSize(std::uint8_t datatype) {
  using F = pcl::PCLPointField;
  switch (datatype) {
    case F::INT8:
    case F::UINT8:
      return 1;
    case F::INT16:
    case F::UINT16:
      return 2;
    case F::INT32:
    case F::UINT32:
    case F::FLOAT32:
      return 4;
    case F::FLOAT64:
      return 8;
    default:
      return 0;
  }
}

// True for a whole decimal number as PCL writes them (also nan and inf).
bool IsNumber(const std::string& word) {
  char* end = nullptr;
  std::strtod(word.c_str(), &end);
  return end != word.c_str() && *end == '\0';
}

// PCL crashes on some malformed headers and maps binary bodies without checking their length, so
// the header and the body size are checked here before PCL sees the file.
void Preflight(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, "cannot be opened");
  std::size_t fields = 0;
  std::uint64_t width = 0, height = 0, points = 0;
  std::vector<std::uint64_t> sizes, counts;
  std::vector<std::string> types;
  bool has[4] = {false, false, false, false};  // FIELDS WIDTH HEIGHT POINTS
  std::string line, data;
  for (int number = 1; data.empty(); ++number) {
    if (!std::getline(in, line) || in.tellg() > (1 << 16)) {
      Fail(path, "not a PCD file (no DATA line in its header)");
    }
    if (!line.empty() && line.back() == '\r') line.pop_back();
    for (const char c : line) {
      if (static_cast<unsigned char>(c) < 0x20 && c != '\t') {
        Fail(path, "not a PCD file (binary data in header line " + std::to_string(number) + ")");
      }
    }
    std::istringstream words(line);
    std::string key;
    if (line.empty()) continue;
    // PCL's header parser reads past the end of a line of blanks only (and segfaults).
    if (!(words >> key)) {
      Fail(path, "bad PCD header: line " + std::to_string(number) + " holds only blanks");
    }
    if (key[0] == '#') continue;
    std::vector<std::string> args;
    for (std::string w; words >> w;) args.push_back(w);
    auto number_arg = [&](std::uint64_t* v) {
      std::size_t used = 0;
      try {
        if (args.size() == 1) *v = std::stoull(args[0], &used);
      } catch (const std::exception&) {
      }
      if (used == 0 || used != args[0].size() || *v > 0xFFFFFFFFu) {
        Fail(path, "malformed PCD header line '" + line + "'");
      }
    };
    if (key == "FIELDS" || key == "COLUMNS") {
      fields = args.size(), has[0] = true;
    } else if (key == "SIZE") {
      sizes.clear();
      for (const auto& a : args) {
        if (a != "1" && a != "2" && a != "4" && a != "8") {
          Fail(path, "bad PCD field size '" + a + "'");
        }
        sizes.push_back(std::stoull(a));
      }
    } else if (key == "TYPE") {
      types = args;
      for (const auto& a : args) {
        if (a != "F" && a != "I" && a != "U") Fail(path, "bad PCD field type '" + a + "'");
      }
    } else if (key == "COUNT") {
      counts.clear();
      for (const auto& a : args) {
        const std::uint64_t c = std::strtoull(a.c_str(), nullptr, 10);
        if (c == 0 || c > 1'000'000) Fail(path, "bad PCD field count '" + a + "'");
        counts.push_back(c);
      }
    } else if (key == "WIDTH") {
      number_arg(&width), has[1] = true;
    } else if (key == "HEIGHT") {
      number_arg(&height), has[2] = true;
    } else if (key == "POINTS") {
      number_arg(&points), has[3] = true;
    } else if (key == "DATA") {
      data = args.empty() ? "?" : args[0];
    } else if (key != "VERSION" && key != "VIEWPOINT") {
      Fail(path, "not a PCD file (unknown header line '" + line.substr(0, 40) + "')");
    }
  }
  if (!has[0] || fields == 0) Fail(path, "PCD header has no FIELDS");
  if (counts.empty()) counts.assign(fields, 1);
  if (sizes.size() != fields || types.size() != fields || counts.size() != fields) {
    Fail(path, "PCD header has " + std::to_string(fields) + " FIELDS but " +
                   std::to_string(sizes.size()) + " SIZEs, " + std::to_string(types.size()) +
                   " TYPEs and " + std::to_string(counts.size()) + " COUNTs");
  }
  for (std::size_t i = 0; i < fields; ++i) {
    if (types[i] == "F" && sizes[i] != 4 && sizes[i] != 8) {
      Fail(path, "PCD field " + std::to_string(i + 1) + " is a float of " +
                     std::to_string(sizes[i]) + " bytes");
    }
  }
  if (!has[1] || !has[3]) Fail(path, "PCD header has no WIDTH or POINTS");
  if (!has[2]) height = 1;
  std::uint64_t point_size = 0, values = 0;
  for (std::size_t i = 0; i < fields; ++i) point_size += sizes[i] * counts[i], values += counts[i];
  if (width * height != points) {
    Fail(path, "PCD header: WIDTH * HEIGHT = " + std::to_string(width * height) + " but POINTS " +
                   std::to_string(points));
  }
  if (!in.eof() && (data == "binary" || data == "binary_compressed")) {
    // PCL keeps parsing header lines after DATA while they start with a header word.
    const auto body_start = in.tellg();
    std::string head(10, '\0');
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(in.gcount()));
    for (const char* word : {"#", "VERSION", "FIELDS", "COLUMNS", "SIZE", "TYPE", "COUNT", "WIDTH",
                             "HEIGHT", "VIEWPOINT", "POINTS", "DATA"}) {
      if (head.starts_with(word)) {
        Fail(path,
             std::string("corrupt: the binary data begins with the header word '") + word + "'");
      }
    }
    in.clear();
    in.seekg(body_start);
  }
  const std::uint64_t file_size = fs::file_size(path);
  const std::uint64_t data_idx = in.eof() ? file_size : static_cast<std::uint64_t>(in.tellg());
  const std::uint64_t left = file_size - data_idx;
  if (data == "ascii") {
    std::uint64_t rows = 0;
    for (std::string row; std::getline(in, row);) {
      std::istringstream words(row);
      std::uint64_t n = 0;
      for (std::string w; words >> w; ++n) {
        if (!IsNumber(w)) {  // PCL would read it as 0
          Fail(path, "corrupt ascii data at point " + std::to_string(rows + 1) + ": '" +
                         w.substr(0, 40) + "' is not a number");
        }
      }
      if (n == 0) continue;
      if (n != values || ++rows > points) {
        Fail(path, "corrupt or truncated ascii data at point " + std::to_string(rows) + " (" +
                       std::to_string(n) + " values, expected " + std::to_string(values) + ")");
      }
    }
    if (rows != points) {
      Fail(path, "truncated: " + std::to_string(rows) + " of " + std::to_string(points) +
                     " ascii points");
    }
  } else if (data == "binary") {
    if (left < points * point_size) {
      Fail(path, "truncated: " + std::to_string(left) + " bytes of binary data, expected " +
                     std::to_string(points * point_size));
    }
  } else if (data == "binary_compressed") {
    std::uint32_t block[2] = {0, 0};
    if (left < sizeof(block) || !in.read(reinterpret_cast<char*>(block), sizeof(block))) {
      Fail(path, "truncated: no compressed data block");
    }
    if (left - sizeof(block) < block[0]) {
      Fail(path, "truncated: " + std::to_string(left - sizeof(block)) +
                     " bytes of compressed data, header says " + std::to_string(block[0]));
    }
    if (block[1] != points * point_size) {
      Fail(path, "corrupt: compressed block unpacks to " + std::to_string(block[1]) +
                     " bytes, expected " + std::to_string(points * point_size));
    }
  } else {
    Fail(path, "unknown PCD DATA type '" + data + "'");
  }
}

PointCloud FromCloud2(const fs::path& path, const pcl::PCLPointCloud2& cloud) {
  const pcl::PCLPointField* xyz[3] = {nullptr, nullptr, nullptr};
  for (const auto& f : cloud.fields) {
    if (f.name.size() == 1 && f.name[0] >= 'x' && f.name[0] <= 'z') xyz[f.name[0] - 'x'] = &f;
  }
  for (int i = 0; i < 3; ++i) {
    if (xyz[i] == nullptr) Fail(path, std::string("no '") + char('x' + i) + "' field");
    const std::size_t size = ScalarSize(xyz[i]->datatype);
    if (size == 0 || xyz[i]->offset + size > cloud.point_step) {
      Fail(path, std::string("field '") + char('x' + i) + "' has an unsupported type");
    }
  }
  const std::uint64_t n = std::uint64_t{cloud.width} * cloud.height;
  if (cloud.data.size() < n * cloud.point_step)
    Fail(path, "corrupt cloud: data shorter than header");

  PointCloud out;
  out.width = static_cast<int>(cloud.width);
  out.height = static_cast<int>(cloud.height);
  out.points.resize(n);
  const Eigen::Vector3f invalid =
      Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  for (std::uint64_t i = 0; i < n; ++i) {
    const std::uint8_t* p = cloud.data.data() + i * cloud.point_step;
    Eigen::Vector3f& q = out.points[i];
    for (int k = 0; k < 3; ++k) q[k] = LoadScalar(p + xyz[k]->offset, xyz[k]->datatype);
    // An organized cloud is a camera's image: a point at or behind it (z <= 0, such as the
    // (0, 0, 0) some drivers write for a hole) is no measurement.
    if (!IsValidPoint(q) || (out.organized() && !(q.z() > 0.0f))) q = invalid;
  }
  return out;
}

// Checks a PLY header, and for binary files that the vertex block is complete, before PCL (whose
// reader does not notice truncated files) sees it. A list property of the vertex element is
// refused: PCL sizes it by the first vertex's list and aborts on a longer one (an assert).
void PreflightPly(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, "cannot open");
  std::string line;
  if (!std::getline(in, line) || line.rfind("ply", 0) != 0) Fail(path, "not a PLY file");
  std::string format;
  std::uint64_t vertices = 0, stride = 0, props = 0;
  bool in_vertex = false, first_element = true, vertex_first = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (word == "format") {
      words >> format;
    } else if (word == "element") {
      std::string name;
      words >> name;
      in_vertex = name == "vertex";
      if (in_vertex) {
        if (!(words >> vertices)) Fail(path, "bad vertex count");
        vertex_first = first_element;
      }
      first_element = false;
    } else if (word == "property" && in_vertex) {
      std::string type;
      words >> type;
      static const std::pair<const char*, int> kSizes[] = {
          {"char", 1},  {"uchar", 1},   {"int8", 1},   {"uint8", 1},  {"short", 2}, {"ushort", 2},
          {"int16", 2}, {"uint16", 2},  {"int", 4},    {"uint", 4},   {"int32", 4}, {"uint32", 4},
          {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
      int size = 0;
      for (const auto& [t, n] : kSizes) size = type == t ? n : size;
      if (type == "list") Fail(path, "a list property in the vertex element is not supported");
      stride += static_cast<std::uint64_t>(size);
      ++props;
    } else if (word == "end_header") {
      if (format.empty()) Fail(path, "PLY header without a format line");
      if (vertices == 0) Fail(path, "PLY file without vertices");
      const auto body = static_cast<std::uint64_t>(in.tellg());
      const std::uint64_t left = fs::file_size(path) - std::min(body, fs::file_size(path));
      if (format != "ascii" && vertex_first) {
        if (vertices > left || left < vertices * stride) Fail(path, "truncated PLY data");
      }
      // At the least a byte a vertex (ascii: a value and a separator a property), before PCL
      // allocates what the header announces.
      const std::uint64_t min_row = format == "ascii" ? 2 * std::max<std::uint64_t>(props, 1) : 1;
      if (vertices > left / min_row) {
        Fail(path, "truncated: the header announces " + std::to_string(vertices) +
                       " vertices, the file holds " + std::to_string(left) + " bytes of data");
      }
      return;
    }
  }
  Fail(path, "PLY header without end_header");
}
}  // namespace

PointCloud ReadPcd(const fs::path& path) {
  SilencePcl();
  std::error_code ec;
  if (!fs::exists(path, ec)) Fail(path, "no such file");
  if (!fs::is_regular_file(path, ec)) Fail(path, "not a regular file");

  Preflight(path);
  pcl::PCDReader reader;
  pcl::PCLPointCloud2 cloud;
  try {
    if (reader.read(path.string(), cloud) < 0) Fail(path, "corrupt PCD data");
  } catch (const pcl::PCLException& e) {
    Fail(path, std::string("corrupt PCD: ") + e.what());
  } catch (const std::exception& e) {  // PCL's header parser also throws std::out_of_range
    Fail(path, std::string("corrupt PCD: ") + e.what());
  }

  return FromCloud2(path, cloud);
}

PointCloud ReadPly(const fs::path& path) {
  SilencePcl();
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) Fail(path, "no such file");
  PreflightPly(path);
  pcl::PLYReader reader;
  pcl::PCLPointCloud2 cloud;
  try {
    if (reader.read(path.string(), cloud) < 0) Fail(path, "corrupt PLY data");
  } catch (const pcl::PCLException& e) {
    Fail(path, std::string("corrupt PLY: ") + e.what());
  }
  return FromCloud2(path, cloud);
}

void WritePcd(const fs::path& path, const PointCloud& cloud) {
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float));
  if (cloud.width < 0 || cloud.height < 0 ||
      std::size_t(cloud.width) * std::size_t(cloud.height) != cloud.points.size()) {
    Fail(path, "cannot write a cloud of " + std::to_string(cloud.points.size()) + " points as " +
                   std::to_string(cloud.width) + "x" + std::to_string(cloud.height));
  }
  std::ostringstream header;
  header << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\n"
         << "TYPE F F F\nCOUNT 1 1 1\nWIDTH " << cloud.width << "\nHEIGHT " << cloud.height
         << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << cloud.points.size() << "\nDATA binary\n";
  WriteFileAtomically(path, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << header.str();
    out.write(reinterpret_cast<const char*>(cloud.points.data()),
              static_cast<std::streamsize>(cloud.points.size() * sizeof(Eigen::Vector3f)));
    out.close();
    if (!out) Fail(path, "write failed");
  });
}

}  // namespace pushgrasp::pcd_module

extern "C" const pushgrasp::pcd_module::Table* pushgrasp_io_pcl_module() {
  namespace m = pushgrasp::pcd_module;
  static const m::Table table{m::kAbiVersion, &m::ReadPcd, &m::ReadPly, &m::WritePcd};
  return &table;
}
