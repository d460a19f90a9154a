// A program built against the installed pushgrasp (find_package(pushgrasp CONFIG)): reads a 16-bit
// depth image in millimetres with its camera file (our YAML or PCL's grabber XML), or an organized
// PCD cloud, runs S1 (the organized segmenter) and S2 (the grasp hypotheses), and prints the
// segments and the grasps in the camera frame.
//
// Usage: pushgrasp_consumer DEPTH.{png,tiff} CAMERA.{yaml,xml}
//        pushgrasp_consumer CLOUD.pcd

#include <cstdio>
#include <exception>
#include <optional>
#include <stdexcept>
#include <string>

#include "pushgrasp/core/grasp/hypotheses.h"
#include "pushgrasp/core/perception/organized_segmenter.h"
#include "pushgrasp/core/types.h"
#include "pushgrasp/io/camera_info.h"
#include "pushgrasp/io/image.h"
#include "pushgrasp/io/pcd.h"

namespace {

pushgrasp::PointCloud Load(int argc, char** argv) {
  if (argc == 2) return pushgrasp::ReadPointCloud(argv[1]);
  if (argc != 3) throw std::invalid_argument("usage: pushgrasp_consumer DEPTH CAMERA | CLOUD.pcd");
  const pushgrasp::CameraInfo camera = pushgrasp::ReadCameraInfo(argv[2]);
  const pushgrasp::DepthImage depth = pushgrasp::ReadDepthImage(argv[1], camera.depth_scale);
  pushgrasp::CameraIntrinsics k = camera.intrinsics;
  if (k.width == 0 && k.height == 0) {  // grabber XML: the size comes from the image
    k.width = depth.width;
    k.height = depth.height;
  }
  pushgrasp::PointCloud cloud_C;
  pushgrasp::DepthToCloud(depth, k, &cloud_C);
  return cloud_C;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const pushgrasp::PointCloud cloud_C = Load(argc, argv);
    if (!cloud_C.organized()) throw std::invalid_argument(std::string(argv[1]) + ": not organized");

    pushgrasp::OrganizedSegmenter segmenter;  // the paper's parameters
    pushgrasp::SegmentationResult segmentation;
    segmenter.Segment(cloud_C, std::nullopt, &segmentation);
    std::printf("input %s: %dx%d, %d valid points; S1 %s, %zu segments\n", argv[1], cloud_C.width,
                cloud_C.height, segmentation.num_valid_points,
                std::string(pushgrasp::ToString(segmentation.status)).c_str(),
                segmentation.segments.size());
    for (const pushgrasp::Segment& s : segmentation.segments) {
      std::printf("segment %d: %d points, centroid_C (%.3f, %.3f, %.3f) m, %.3f m high\n", s.id,
                  s.num_points(), s.centroid_C.x(), s.centroid_C.y(), s.centroid_C.z(),
                  s.max_height_m);
    }

    pushgrasp::GraspWorkspace ws;
    pushgrasp::GraspResult grasps;
    pushgrasp::GenerateHypotheses(segmentation, pushgrasp::GraspParams{}, &ws, &grasps);
    std::printf("S2: %zu grasp hypotheses\n", grasps.hypotheses.size());
    for (const pushgrasp::GraspHypothesis& g : grasps.hypotheses) {
      const Eigen::Vector3f p_C = g.X_FG.translation();
      const Eigen::Vector3f size = g.box.size();
      std::printf(
          "grasp on segment %d: at (%.3f, %.3f, %.3f) m, opening %.3f m, box %.3f x %.3f x "
          "%.3f m\n",
          g.segment_id, p_C.x(), p_C.y(), p_C.z(), g.opening_m, size.x(), size.y(), size.z());
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pushgrasp_consumer: %s\n", e.what());
    return 1;
  }
}
