#include "pushgrasp/io/pcd.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/exceptions.h>
#include <pcl/io/pcd_io.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>

#include "pushgrasp/io/atomic_file.h"
#include "pushgrasp/io/error.h"

namespace pushgrasp {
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

// PCL maps binary bodies without checking their length; a truncated file must be caught first.
void CheckBodySize(const fs::path& path, const pcl::PCLPointCloud2& header, int data_type,
                   std::uint64_t data_idx) {
  const std::uint64_t file_size = fs::file_size(path);
  const std::uint64_t points = std::uint64_t{header.width} * header.height;
  const std::uint64_t body = points * header.point_step;
  const std::uint64_t left = file_size > data_idx ? file_size - data_idx : 0;
  if (data_type == 0) {
    std::uint64_t values = 0;
    for (const auto& f : header.fields) values += f.count;
    if (points > 0 && 2 * points * values > left + 1) {
      Fail(path, "truncated: " + std::to_string(left) + " bytes of ascii data for " +
                     std::to_string(points) + " points");
    }
  } else if (data_type == 1) {
    if (left < body) {
      Fail(path, "truncated: " + std::to_string(left) + " bytes of binary data, expected " +
                     std::to_string(body));
    }
  } else {
    std::uint32_t sizes[2] = {0, 0};
    std::ifstream in(path, std::ios::binary);
    in.seekg(static_cast<std::streamoff>(data_idx));
    if (left < sizeof(sizes) || !in.read(reinterpret_cast<char*>(sizes), sizeof(sizes))) {
      Fail(path, "truncated: no compressed data block");
    }
    if (left - sizeof(sizes) < sizes[0]) {
      Fail(path, "truncated: " + std::to_string(left - sizeof(sizes)) +
                     " bytes of compressed data, header says " + std::to_string(sizes[0]));
    }
    if (sizes[1] != body) {
      Fail(path, "corrupt: compressed block unpacks to " + std::to_string(sizes[1]) +
                     " bytes, expected " + std::to_string(body));
    }
  }
}

}  // namespace

PointCloud ReadPcd(const fs::path& path) {
  SilencePcl();
  std::error_code ec;
  if (!fs::exists(path, ec)) Fail(path, "no such file");
  if (!fs::is_regular_file(path, ec)) Fail(path, "not a regular file");

  pcl::PCDReader reader;
  pcl::PCLPointCloud2 cloud;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0;
  int data_type = 0;
  unsigned int data_idx = 0;
  try {
    if (reader.readHeader(path.string(), cloud, origin, orientation, version, data_type, data_idx) <
        0) {
      Fail(path, "not a PCD file or malformed PCD header");
    }
    CheckBodySize(path, cloud, data_type, data_idx);
    if (reader.read(path.string(), cloud, origin, orientation, version) < 0) {
      Fail(path, "corrupt PCD data");
    }
  } catch (const pcl::PCLException& e) {
    Fail(path, std::string("corrupt PCD: ") + e.what());
  } catch (const std::bad_alloc&) {
    Fail(path, "corrupt PCD: header asks for more memory than available");
  }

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
  if (cloud.data.size() < n * cloud.point_step) Fail(path, "corrupt PCD: data shorter than header");

  PointCloud out;
  out.width = static_cast<int>(cloud.width);
  out.height = static_cast<int>(cloud.height);
  out.points.resize(n);
  for (std::uint64_t i = 0; i < n; ++i) {
    const std::uint8_t* p = cloud.data.data() + i * cloud.point_step;
    for (int k = 0; k < 3; ++k) out.points[i][k] = LoadScalar(p + xyz[k]->offset, xyz[k]->datatype);
  }
  return out;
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

}  // namespace pushgrasp
