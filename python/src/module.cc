// The Python module `pushgrasp`: S1 + S2 on a numpy depth image read in place (the path of
// `pushgrasp detect`), the temporal filter over a stream, the PCD and depth-image readers and the
// YAML configuration, over the core, io and reference libraries. README.md beside this
// folder shows it in use; every function's docstring states shapes, dtypes, frames and errors.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "pushgrasp/core/filter/temporal_filter.h"
#include "pushgrasp/core/grasp/hypotheses.h"
#include "pushgrasp/core/perception/segmentation.h"
#include "pushgrasp/core/types.h"
#include "pushgrasp/io/camera_info.h"
#include "pushgrasp/io/config.h"
#include "pushgrasp/io/error.h"
#include "pushgrasp/io/image.h"
#include "pushgrasp/io/pcd.h"
#include "pushgrasp/reference/pcl_segmenter.h"

namespace pushgrasp::python {

/// The depth_m argument, taken as it comes (DepthView checks it), shown in signatures as an array.
struct DepthArgument {
  pybind11::object array;
};

}  // namespace pushgrasp::python

namespace pybind11::detail {
template <>
struct type_caster<pushgrasp::python::DepthArgument> {
  PYBIND11_TYPE_CASTER(pushgrasp::python::DepthArgument,
                       const_name("numpy.ndarray[float32[H, W]]"));
  bool load(handle src, bool) {
    value.array = reinterpret_borrow<object>(src);
    return true;
  }
};
}  // namespace pybind11::detail

namespace pushgrasp::python {
namespace {

namespace py = pybind11;
namespace fs = std::filesystem;
using namespace pybind11::literals;

static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "points are read as float triples");

// ---- numpy helpers -------------------------------------------------------------------------

// An array over `values`, which it takes over (no copy): a capsule owns the vector.
template <typename T, typename Element = T>
py::array Adopt(std::vector<Element>&& values, const std::vector<py::ssize_t>& shape) {
  auto* owner = new std::vector<Element>(std::move(values));
  py::capsule base(owner, [](void* p) { delete static_cast<std::vector<Element>*>(p); });
  return py::array_t<T>(shape, reinterpret_cast<const T*>(owner->data()), base);
}

py::array_t<float> Vectors(const std::vector<Eigen::Vector3f>& v) {
  py::array_t<float> a({static_cast<py::ssize_t>(v.size()), py::ssize_t{3}});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < v.size(); ++i) {
    for (int c = 0; c < 3; ++c) m(static_cast<py::ssize_t>(i), c) = v[i](c);
  }
  return a;
}

py::array_t<float> Matrix4(const Eigen::Matrix4f& M) {
  py::array_t<float> a({4, 4});
  auto m = a.mutable_unchecked<2>();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) m(r, c) = M(r, c);
  }
  return a;
}

py::array StringArray(const std::vector<std::string>& values) {
  py::list list;
  for (const std::string& v : values) list.append(v);
  return py::module_::import("numpy").attr("array")(list, "dtype"_a = "U");
}

// Any array-like as a C-contiguous float64 array (a converted copy: only for small inputs such as
// poses and hypothesis sets, never for depth), or a TypeError naming the argument.
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
DoubleArray Doubles(const py::handle& obj, const char* name) {
  auto a = DoubleArray::ensure(obj);
  if (!a) throw py::type_error(std::string(name) + " must be an array of numbers");
  return a;
}

std::string Shape(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

// ---- the depth image, read in place ----------------------------------------------------------

// The view S1 reads: the numpy buffer itself. Anything that would need a copy is refused rather
// than converted behind the caller's back.
DepthImageView DepthView(const DepthArgument& arg) {
  const py::handle obj = arg.array;
  if (!py::isinstance<py::array>(obj)) {
    throw py::type_error("depth_m must be a numpy.ndarray of float32, got " +
                         std::string(py::str(py::type::handle_of(obj).attr("__name__"))));
  }
  const auto a = py::reinterpret_borrow<py::array>(obj);
  if (!py::isinstance<py::array_t<float>>(obj)) {
    throw py::type_error("depth_m must have dtype float32 in native byte order, got " +
                         std::string(py::str(a.dtype())) +
                         " (convert with numpy.ascontiguousarray(depth_m, dtype=numpy.float32))");
  }
  if (a.ndim() != 2) {
    throw py::value_error("depth_m must be 2-D (height, width), got shape " + Shape(a));
  }
  if (!(a.flags() & py::array::c_style)) {
    throw py::value_error(
        "depth_m must be C-contiguous (it is read in place, not copied); got a strided view, "
        "convert with numpy.ascontiguousarray(depth_m)");
  }
  if (reinterpret_cast<std::uintptr_t>(a.data()) % alignof(float) != 0) {
    throw py::value_error("depth_m is not aligned to 4 bytes (copy it with depth_m.copy())");
  }
  if (a.shape(0) == 0 || a.shape(1) == 0) {
    throw py::value_error("depth_m is empty, shape " + Shape(a));
  }
  if (a.shape(0) > INT_MAX || a.shape(1) > INT_MAX) {
    throw py::value_error("depth_m is too large, shape " + Shape(a));
  }
  return {static_cast<int>(a.shape(1)),
          static_cast<int>(a.shape(0)),
          {static_cast<const float*>(a.data()), static_cast<std::size_t>(a.size())}};
}

// The same rule as `pushgrasp detect --plane`: a non-zero finite normal, normalised with d.
std::optional<Plane> PlaneArgument(const py::object& obj) {
  if (obj.is_none()) return std::nullopt;
  const auto a = Doubles(obj, "plane");
  const double* v = a.data();
  if (a.size() != 4) {
    throw py::value_error("plane must be 4 numbers (nx, ny, nz, d), got shape " + Shape(a));
  }
  const Eigen::Vector3d n(v[0], v[1], v[2]);
  if (!(n.norm() > 1e-9) || !n.allFinite() || !std::isfinite(v[3])) {
    throw py::value_error("plane: the normal must be non-zero and finite, and d finite");
  }
  Plane p;
  p.normal = (n / n.norm()).cast<float>();
  p.d = static_cast<float>(v[3] / n.norm());
  return p;
}

// X_FC as a rigid transform, or a ValueError naming it.
Eigen::Isometry3f PoseArgument(const py::object& obj, const char* name) {
  if (obj.is_none()) return Eigen::Isometry3f::Identity();
  const auto a = Doubles(obj, name);
  if (a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4) {
    throw py::value_error(std::string(name) + " must be a 4x4 matrix, got shape " + Shape(a));
  }
  const Eigen::Matrix4d M =
      Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(a.data());
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  const bool rigid = M.allFinite() && M.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1)) &&
                     (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-4 &&
                     R.determinant() > 0;
  if (!rigid) {
    throw py::value_error(std::string(name) +
                          " must be a rigid transform: a rotation, a translation and the last "
                          "row 0 0 0 1, all finite");
  }
  Eigen::Isometry3f X = Eigen::Isometry3f::Identity();
  X.linear() = R.cast<float>();
  X.translation() = M.topRightCorner<3, 1>().cast<float>();
  return X;
}

// A missing file is a FileNotFoundError (an OSError) naming it, before io says the same in its own
// words; io's other failures are pushgrasp.IoError, an OSError too.
void RequireFile(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    errno = ENOENT;
    PyErr_SetFromErrnoWithFilename(PyExc_OSError, path.c_str());
    throw py::error_already_set();
  }
}

// ---- detection ------------------------------------------------------------------------------

// What one frame gave, in plain C++ (built without the GIL, turned into Python objects after).
struct Detection {
  SegmentationResult seg;
  GraspResult grasps;
  std::string backend;
  int width = 0;
  int height = 0;
};

// S1 + S2 as `pushgrasp detect` runs them on a depth image: DepthToCloud, the backend
// ChooseBackend picks (made again only when it changes), Segment, GenerateHypotheses. It keeps
// its segmenter and buffers between frames; a mutex makes it safe to share between threads.
class Detector {
 public:
  Detector(const Config& config, std::string backend)
      : config_(config), requested_(std::move(backend)) {
    if (requested_ != "organized" && requested_ != "pcl") {
      throw std::invalid_argument("backend must be 'organized' or 'pcl', got '" + requested_ + "'");
    }
    config_.segmentation.Validate();
    config_.grasp.Validate();
  }

  Detection Detect(const DepthImageView& depth, const CameraIntrinsics& intrinsics,
                   const std::optional<Plane>& plane_C) {
    std::lock_guard<std::mutex> lock(mutex_);
    DepthToCloud(depth, intrinsics, &cloud_C_);
    const std::string backend(ChooseBackend(requested_, cloud_C_));
    if (backend != active_) {
      segmenter_ = MakeSegmenter(backend, config_.segmentation);
      active_ = backend;
    }
    Detection d;
    segmenter_->Segment(cloud_C_, plane_C, &d.seg);
    GenerateHypotheses(d.seg, config_.grasp, &ws_, &d.grasps);
    d.backend = backend;
    d.width = depth.width;
    d.height = depth.height;
    if (d.seg.labels.empty()) {  // unorganized input: the segments' pixel indices
      d.seg.labels.assign(cloud_C_.size(), 0);
      for (const Segment& s : d.seg.segments) {
        for (const std::int32_t i : d.seg.SegmentIndices(s)) {
          d.seg.labels[static_cast<std::size_t>(i)] = static_cast<std::uint16_t>(s.id);
        }
      }
    }
    return d;
  }

  const Config& config() const { return config_; }
  const std::string& backend() const { return requested_; }

 private:
  Config config_;
  std::string requested_;
  std::string active_;
  std::unique_ptr<Segmenter> segmenter_;
  PointCloud cloud_C_;
  GraspWorkspace ws_;
  std::mutex mutex_;
};

// The Python view of a Detection. `hypotheses_C` keeps the exact poses for TemporalFilter.push.
struct DetectResult {
  std::string status;
  std::string backend;
  int width = 0;
  int height = 0;
  py::array labels;
  py::dict segments;
  py::dict hypotheses;
  py::array plane;
  py::array X_CP;
  int num_valid_points = 0;
  int num_outliers = 0;
  int num_ground_points = 0;
  py::dict timing_ms;
  std::vector<GraspHypothesis> hypotheses_C;
};

// Hypothesis arrays: segment (M,), position (M, 3), quaternion w, x, y, z (M, 4), opening (M,),
// the quaternion taken from the rotation as `pushgrasp detect` reports it.
template <typename Get>
py::dict HypothesisArrays(std::size_t m, const Get& get) {
  const auto n = static_cast<py::ssize_t>(m);
  py::array_t<std::int32_t> segment(n);
  py::array_t<float> position({n, py::ssize_t{3}}), quaternion({n, py::ssize_t{4}}), opening(n);
  auto s = segment.mutable_unchecked<1>();
  auto p = position.mutable_unchecked<2>();
  auto q = quaternion.mutable_unchecked<2>();
  auto o = opening.mutable_unchecked<1>();
  for (py::ssize_t i = 0; i < n; ++i) {
    const GraspHypothesis& g = get(static_cast<std::size_t>(i));
    const Eigen::Quaternionf r(g.X_FG.linear());
    s(i) = g.segment_id;
    for (int c = 0; c < 3; ++c) p(i, c) = g.X_FG.translation()(c);
    q(i, 0) = r.w(), q(i, 1) = r.x(), q(i, 2) = r.y(), q(i, 3) = r.z();
    o(i) = g.opening_m;
  }
  return py::dict("segment"_a = segment, "position"_a = position, "quaternion"_a = quaternion,
                  "opening"_a = opening);
}

DetectResult ToPython(Detection&& d) {
  const SegmentationResult& seg = d.seg;
  DetectResult r;
  r.status = std::string(ToString(seg.status));
  r.backend = d.backend;
  r.width = d.width;
  r.height = d.height;
  r.labels = Adopt<std::uint16_t>(std::move(d.seg.labels), {d.height, d.width});
  const auto n = static_cast<py::ssize_t>(seg.segments.size());
  py::array_t<std::int32_t> id(n), num_points(n);
  py::array_t<float> max_height(n), box_yaw(n);
  std::vector<Eigen::Vector3f> centroid, box_center, box_size;
  std::vector<std::string> verdict;
  for (py::ssize_t i = 0; i < n; ++i) {
    const Segment& s = seg.segments[static_cast<std::size_t>(i)];
    const SegmentBox& b = d.grasps.boxes[static_cast<std::size_t>(i)];
    id.mutable_at(i) = s.id;
    num_points.mutable_at(i) = s.num_points();
    max_height.mutable_at(i) = s.max_height_m;
    box_yaw.mutable_at(i) = b.trimmed.footprint.yaw;
    centroid.push_back(s.centroid_C);
    box_center.push_back(seg.X_CP * b.trimmed.center_P());
    box_size.push_back(b.trimmed.size());
    verdict.emplace_back(ToString(b.verdict));
  }
  r.segments = py::dict("id"_a = id, "num_points"_a = num_points, "centroid"_a = Vectors(centroid),
                        "max_height"_a = max_height, "box_center"_a = Vectors(box_center),
                        "box_size"_a = Vectors(box_size), "box_yaw"_a = box_yaw,
                        "verdict"_a = StringArray(verdict));
  r.hypotheses_C = d.grasps.hypotheses;
  r.hypotheses = HypothesisArrays(
      r.hypotheses_C.size(), [&](std::size_t i) -> const auto& { return r.hypotheses_C[i]; });
  py::array_t<float> plane(4);
  for (int c = 0; c < 3; ++c) plane.mutable_at(c) = seg.plane_C.normal(c);
  plane.mutable_at(3) = seg.plane_C.d;
  r.plane = plane;
  r.X_CP = Matrix4(seg.X_CP.matrix());
  r.num_valid_points = seg.num_valid_points;
  r.num_outliers = seg.num_outliers;
  r.num_ground_points = seg.num_ground_points;
  r.timing_ms =
      py::dict("outlier_removal"_a = seg.timing.outlier_ms, "plane"_a = seg.timing.plane_ms,
               "clustering"_a = seg.timing.cluster_ms, "segmentation"_a = seg.timing.total_ms,
               "hypotheses"_a = d.grasps.timing.total_ms,
               "total"_a = seg.timing.total_ms + d.grasps.timing.total_ms);
  return r;
}

DetectResult RunDetector(Detector& detector, const DepthArgument& depth_m, double fx, double fy,
                         double cx, double cy, const py::object& plane) {
  const DepthImageView view = DepthView(depth_m);
  const std::optional<Plane> plane_C = PlaneArgument(plane);
  const CameraIntrinsics k{view.width, view.height, fx, fy, cx, cy};
  Detection d;
  {
    py::gil_scoped_release release;
    d = detector.Detect(view, k, plane_C);
  }
  return ToPython(std::move(d));
}

// ---- the temporal filter --------------------------------------------------------------------

class TemporalFilter {
 public:
  explicit TemporalFilter(const TemporalFilterParams& params) : params_(params) {
    params_.Validate();
  }

  void PushResult(const DetectResult& result, const py::object& X_FC) {
    const Eigen::Isometry3f X = PoseArgument(X_FC, "X_FC");
    std::vector<GraspHypothesis> in_F;
    in_F.reserve(result.hypotheses_C.size());
    for (const GraspHypothesis& g : result.hypotheses_C) in_F.push_back(TransformHypothesis(X, g));
    PushFrame(in_F, params_, &state_);
  }

  void PushArrays(const py::dict& hypotheses, const py::object& X_FC) {
    const Eigen::Isometry3f X = PoseArgument(X_FC, "X_FC");
    for (const char* key : {"position", "quaternion"}) {
      if (!hypotheses.contains(key)) {
        throw py::value_error(std::string("hypotheses has no '") + key + "' array");
      }
    }
    const auto position = Doubles(py::object(hypotheses["position"]), "position");
    const auto quaternion = Doubles(py::object(hypotheses["quaternion"]), "quaternion");
    if (position.ndim() != 2 || position.shape(1) != 3) {
      throw py::value_error("position must have shape (M, 3), got " + Shape(position));
    }
    const py::ssize_t m = position.shape(0);
    if (quaternion.ndim() != 2 || quaternion.shape(0) != m || quaternion.shape(1) != 4) {
      throw py::value_error("quaternion must have shape (" + std::to_string(m) +
                            ", 4) like position, got " + Shape(quaternion));
    }
    auto optional = [&](const char* key) -> std::optional<DoubleArray> {
      if (!hypotheses.contains(key) || hypotheses[key].is_none()) return std::nullopt;
      auto a = Doubles(py::object(hypotheses[key]), key);
      if (a.ndim() != 1 || a.shape(0) != m) {
        throw py::value_error(std::string(key) + " must have shape (" + std::to_string(m) +
                              ",) like position, got " + Shape(a));
      }
      return a;
    };
    const auto segment = optional("segment");
    const auto opening = optional("opening");
    std::vector<GraspHypothesis> in_F(static_cast<std::size_t>(m));
    for (py::ssize_t i = 0; i < m; ++i) {
      const Eigen::Vector3d p(position.at(i, 0), position.at(i, 1), position.at(i, 2));
      const Eigen::Quaterniond q(quaternion.at(i, 0), quaternion.at(i, 1), quaternion.at(i, 2),
                                 quaternion.at(i, 3));
      const std::string row = "[" + std::to_string(i) + "]";
      if (!p.allFinite()) throw py::value_error("position" + row + " is not finite");
      if (!q.coeffs().allFinite() || !(q.norm() > 1e-6)) {
        throw py::value_error("quaternion" + row + " must be finite and non-zero (w, x, y, z)");
      }
      GraspHypothesis& g = in_F[static_cast<std::size_t>(i)];
      g.X_FG = Eigen::Isometry3f::Identity();
      g.X_FG.linear() = q.normalized().toRotationMatrix().cast<float>();
      g.X_FG.translation() = p.cast<float>();
      if (segment) g.segment_id = static_cast<int>(segment->at(i));
      if (opening) g.opening_m = static_cast<float>(opening->at(i));
      g = TransformHypothesis(X, g);
    }
    PushFrame(in_F, params_, &state_);
  }

  py::dict Filtered() {
    FilterHypotheses(params_, &state_, &filtered_);
    py::dict d = HypothesisArrays(
        filtered_.size(), [&](std::size_t i) -> const auto& { return filtered_[i].hypothesis; });
    const auto n = static_cast<py::ssize_t>(filtered_.size());
    py::array_t<std::int32_t> support(n), cluster_size(n), frame_age(n);
    for (py::ssize_t i = 0; i < n; ++i) {
      const FilteredHypothesis& f = filtered_[static_cast<std::size_t>(i)];
      support.mutable_at(i) = f.support;
      cluster_size.mutable_at(i) = f.cluster_size;
      frame_age.mutable_at(i) = f.frame_age;
    }
    d["support"] = support;
    d["cluster_size"] = cluster_size;
    d["frame_age"] = frame_age;
    return d;
  }

  void Clear() { ClearFrames(&state_); }
  int num_frames() const { return state_.num_frames; }
  const TemporalFilterParams& params() const { return params_; }

 private:
  TemporalFilterParams params_;
  TemporalFilterState state_;
  std::vector<FilteredHypothesis> filtered_;
};

// ---- readers --------------------------------------------------------------------------------

py::array LoadPcd(const fs::path& path) {
  RequireFile(path);
  PointCloud cloud = ReadPcd(path);
  const std::vector<py::ssize_t> shape =
      cloud.organized() ? std::vector<py::ssize_t>{cloud.height, cloud.width, 3}
                        : std::vector<py::ssize_t>{static_cast<py::ssize_t>(cloud.size()), 3};
  return Adopt<float>(std::move(cloud.points), shape);
}

py::array ReadDepth(const fs::path& path, double depth_scale) {
  RequireFile(path);
  DepthImage depth = ReadDepthImage(path, depth_scale);
  return Adopt<float>(std::move(depth.depth_m), {depth.height, depth.width});
}

py::dict ReadCamera(const fs::path& path) {
  RequireFile(path);
  const CameraInfo info = ReadCameraInfo(path);
  const CameraIntrinsics& k = info.intrinsics;
  py::object X_WC = py::none();
  if (info.X_WC) {
    py::array_t<double> a({4, 4});
    auto m = a.mutable_unchecked<2>();
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) m(r, c) = info.X_WC->matrix()(r, c);
    }
    X_WC = a;
  }
  return py::dict("width"_a = k.width, "height"_a = k.height, "fx"_a = k.fx, "fy"_a = k.fy,
                  "cx"_a = k.cx, "cy"_a = k.cy, "depth_scale"_a = info.depth_scale,
                  "X_WC"_a = X_WC);
}

const Config& OrDefault(const Config* config) {
  static const Config kDefaults;
  return config ? *config : kDefaults;
}

// ---- docstrings -----------------------------------------------------------------------------

constexpr const char* kModuleDoc =
    R"(pushgrasp: the perception of the stone-collecting robot from Python.

S1 (segmentation of a depth frame on its support plane) and S2 (grasp hypotheses), exactly as
`pushgrasp detect` runs them, on a numpy depth image read in place; the temporal filter over a
stream; the PCD and depth-image readers; the YAML configuration of `pushgrasp config`.

    import numpy as np, pushgrasp
    depth = pushgrasp.read_depth_image("frame_depth.tiff")        # float32 (H, W), metres
    r = pushgrasp.detect(depth, fx=525, fy=525, cx=320, cy=240)   # paper defaults
    print(r.segments["verdict"], r.hypotheses["position"])

Frames: C is the camera's optical frame (x right, y down, z forward), metres and radians.
Errors: bad parameters, config values and array shapes are ValueError (pushgrasp.ConfigError for
the configuration, a ValueError), wrong types and dtypes TypeError, missing files
FileNotFoundError, unreadable or malformed files pushgrasp.IoError (an OSError).
)";

constexpr const char* kDetectDoc = R"(S1 + S2 on one depth frame; the path of `pushgrasp detect`.

depth_m: numpy.ndarray, float32 (native byte order), shape (H, W), C-contiguous, metres. It is
    read in place, never copied: any other dtype is a TypeError, another ndim, a strided view,
    an unaligned or empty array a ValueError (numpy.ascontiguousarray(depth_m, dtype=numpy.float32)
    converts). 0, negative, NaN and inf pixels are invalid measurements. Do not write to it from
    another thread during the call (the GIL is released while S1 and S2 run).
fx, fy, cx, cy: pinhole intrinsics in pixels (fx, fy finite and > 0), else ValueError naming
    intrinsics.fx etc.
config: a pushgrasp.Config, or None for the paper's defaults.
backend: 'organized' (default, OrganizedSegmenter) or 'pcl' (the PCL reference); a single-row
    image is unorganized and goes to 'pcl', as in `pushgrasp detect`.
plane: optional known support plane (nx, ny, nz, d) in the camera frame; skips the estimate.

Returns a DetectResult (see its docstring). A frame without any valid depth is not an error: its
status is 'no_valid_points' and it has no segments.)";

constexpr const char* kResultDoc =
    R"(What detect found in one frame. Poses and points in the camera frame C, metres.

status: 'ok', 'no_valid_points' or 'no_plane'.
backend: the S1 backend that ran ('organized' or 'pcl').
width, height: the frame's size.
labels: uint16 (H, W): 0 = no segment, k = segment id k.
segments: dict of arrays, N = number of segments, in segment order:
    id int32 (N,), num_points int32 (N,), centroid float32 (N, 3), max_height float32 (N,)
    (above the plane), box_center float32 (N, 3), box_size float32 (N, 3) (length, width,
    height of the trimmed box), box_yaw float32 (N,) (of the length axis in the support-plane
    frame P, see X_CP, rad in [-pi/2, pi/2)), verdict str (N,) ('graspable', 'too_few_points',
    'too_wide', 'too_tall', 'too_small').
hypotheses: dict of arrays, M = number of grasp hypotheses: segment int32 (M,), position float32
    (M, 3), quaternion float32 (M, 4) as w, x, y, z of the grasp frame G (z the approach, into
    the plane; x the direction the hand closes across), opening float32 (M,) in metres.
plane: float32 (4,): nx, ny, nz, d of the support plane n.p + d = 0 (n toward the camera).
X_CP: float32 (4, 4): the support-plane frame P in C.
num_valid_points, num_outliers, num_ground_points: int.
timing_ms: dict of float: outlier_removal, plane, clustering, segmentation, hypotheses, total.)";

constexpr const char* kFilterDoc =
    R"(The spatio-temporal filter over grasp hypotheses (paper III-B): theta' over the last kappa frames.

    f = pushgrasp.TemporalFilter(config)       # config.filter's kappa, eps_T_m, eps_A_rad, l_min
    for depth in frames:
        f.push(detector.detect(depth, 525, 525, 320, 240))
    theta = f.filtered()

Hypotheses are compared in one frame F: push(..., X_FC=pose) expresses a frame's hypotheses in F
first (a 4x4 rigid transform, e.g. the camera pose in the world for a moving camera); without
it F is the camera frame.)";

constexpr const char* kConfigDoc =
    R"(The parameters of S1, S2, the filter and the pipeline (the YAML of `pushgrasp config`).

Config() holds the paper's defaults. Config.from_yaml(path) reads the file `pushgrasp detect
--config` reads; Config.from_yaml_string(text) the same from a string (JSON is YAML too:
Config.from_yaml_string(json.dumps({"segmentation": {"cluster": {"tolerance_m": 0.02}}})).
Unknown keys, wrong types and out-of-range values are pushgrasp.ConfigError (a ValueError) naming
the key; to_yaml() gives every value, resolved.)";

void Bind(py::module_& m) {
  m.doc() = kModuleDoc;
  py::register_exception<IoError>(m, "IoError", PyExc_OSError);
  py::register_exception<ConfigError>(m, "ConfigError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const fs::filesystem_error& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    }
  });

  py::class_<Config>(m, "Config", kConfigDoc)
      .def(py::init<>())
      .def_static(
          "from_yaml",
          [](const fs::path& path) {
            RequireFile(path);
            return LoadConfig(path);
          },
          "path"_a, "Reads a YAML config file (OSError if unreadable, ConfigError for bad keys).")
      .def_static(
          "from_yaml_string",
          [](const std::string& text, const std::string& source_name) {
            try {
              return ParseConfig(text, source_name);
            } catch (const IoError& e) {  // YAML syntax: no file involved, a bad value
              throw ConfigError(e.what());
            }
          },
          "text"_a, "source_name"_a = "<string>",
          "Parses YAML text (ConfigError, a ValueError, for syntax errors and bad keys).")
      .def("to_yaml", &ConfigToYaml, "Every value, resolved, as YAML that from_yaml reads back.")
      .def("__str__", &ConfigToYaml)
      .def("__eq__",
           [](const Config& a, const Config& b) { return ConfigToYaml(a) == ConfigToYaml(b); })
      .def("__repr__", [](const Config& c) {
        return ConfigToYaml(c) == ConfigToYaml(Config{}) ? "pushgrasp.Config() (defaults)"
                                                         : "pushgrasp.Config(...) (see to_yaml())";
      });

  py::class_<DetectResult>(m, "DetectResult", kResultDoc)
      .def_readonly("status", &DetectResult::status)
      .def_readonly("backend", &DetectResult::backend)
      .def_readonly("width", &DetectResult::width)
      .def_readonly("height", &DetectResult::height)
      .def_readonly("labels", &DetectResult::labels)
      .def_readonly("segments", &DetectResult::segments)
      .def_readonly("hypotheses", &DetectResult::hypotheses)
      .def_readonly("plane", &DetectResult::plane)
      .def_readonly("X_CP", &DetectResult::X_CP)
      .def_readonly("num_valid_points", &DetectResult::num_valid_points)
      .def_readonly("num_outliers", &DetectResult::num_outliers)
      .def_readonly("num_ground_points", &DetectResult::num_ground_points)
      .def_readonly("timing_ms", &DetectResult::timing_ms)
      .def("__repr__", [](const DetectResult& r) {
        return "DetectResult(status='" + r.status + "', " + std::to_string(r.width) + "x" +
               std::to_string(r.height) + ", " +
               std::to_string(py::len(py::object(r.segments["id"]))) + " segments, " +
               std::to_string(r.hypotheses_C.size()) + " hypotheses)";
      });

  py::class_<Detector>(m, "Detector",
                       "S1 + S2 with its segmenter and buffers kept between frames (a stream).\n\n"
                       "Detector(config=None, backend='organized'); detect() as pushgrasp.detect.")
      .def(py::init([](const Config* config, std::string backend) {
             return std::make_unique<Detector>(OrDefault(config), std::move(backend));
           }),
           "config"_a = py::none(), "backend"_a = "organized")
      .def("detect", &RunDetector, "depth_m"_a, "fx"_a, "fy"_a, "cx"_a, "cy"_a, py::kw_only(),
           "plane"_a = py::none(), kDetectDoc)
      .def_property_readonly("config", &Detector::config)
      .def_property_readonly("backend", &Detector::backend);

  m.def(
      "detect",
      [](const DepthArgument& depth_m, double fx, double fy, double cx, double cy,
         const Config* config, std::string backend, const py::object& plane) {
        Detector detector(OrDefault(config), std::move(backend));
        return RunDetector(detector, depth_m, fx, fy, cx, cy, plane);
      },
      "depth_m"_a, "fx"_a, "fy"_a, "cx"_a, "cy"_a, "config"_a = py::none(), py::kw_only(),
      "backend"_a = "organized", "plane"_a = py::none(), kDetectDoc);

  py::class_<TemporalFilter>(m, "TemporalFilter", kFilterDoc)
      .def(py::init([](const Config* config) {
             return std::make_unique<TemporalFilter>(OrDefault(config).filter);
           }),
           "config"_a = py::none())
      .def("push", &TemporalFilter::PushResult, "result"_a, "X_FC"_a = py::none(),
           "Adds one frame: a DetectResult's hypotheses (exact poses), dropping the oldest "
           "frame beyond kappa.")
      .def("push", &TemporalFilter::PushArrays, "hypotheses"_a, "X_FC"_a = py::none(),
           "Adds one frame given as a dict of arrays: position (M, 3) and quaternion (M, 4) "
           "w, x, y, z, optionally segment (M,) and opening (M,) (a DetectResult.hypotheses "
           "dict). Non-finite values are a ValueError naming the row.")
      .def("filtered", &TemporalFilter::Filtered,
           "theta' over the frames held, by decreasing support: the hypotheses dict (segment, "
           "position, quaternion, opening) in frame F plus support (|theta_g|), cluster_size and "
           "frame_age (0 = newest frame), each (K,).")
      .def("clear", &TemporalFilter::Clear, "Forgets every frame (the scene changed).")
      .def_property_readonly("num_frames", &TemporalFilter::num_frames,
                             "Frames held, at most kappa.")
      .def_property_readonly("kappa", [](const TemporalFilter& f) { return f.params().kappa; });

  m.def("load_pcd", &LoadPcd, "path"_a,
        "Reads x, y, z of a PCD file (through io's reader, PCL).\n\n"
        "Returns float32 (H, W, 3) for an organized cloud (pixel (u, v) at [v, u], invalid "
        "pixels NaN), (N, 3) otherwise; in the frame the file stores (no VIEWPOINT applied). "
        "FileNotFoundError if missing, pushgrasp.IoError (an OSError) if corrupt.");
  m.def("read_depth_image", &ReadDepth, "path"_a, "depth_scale"_a = 0.001,
        "Reads a 16-bit single-channel PNG or TIFF depth image as float32 (H, W) metres "
        "(depth_scale metres per unit; 0 stays 0, invalid). FileNotFoundError if missing, "
        "pushgrasp.IoError if not a 16-bit grey image, ValueError for a bad depth_scale.");
  m.def("read_camera_info", &ReadCamera, "path"_a,
        "Reads a camera file (our YAML or PCL's grabber XML): dict of width, height (0 when "
        "the file does not give them), fx, fy, cx, cy, depth_scale, X_WC (4x4 float64 or None).");
  m.def(
      "_depth_view",
      [](const DepthArgument& depth_m) {
        const DepthImageView v = DepthView(depth_m);
        return py::make_tuple(reinterpret_cast<std::uintptr_t>(v.depth_m.data()), v.height,
                              v.width);
      },
      "depth_m"_a,
      "Internal, for the tests: (address, height, width) of the buffer detect reads, to show "
      "it is the array's own.");
}

}  // namespace
}  // namespace pushgrasp::python

PYBIND11_MODULE(pushgrasp, m) { pushgrasp::python::Bind(m); }
