// The PCL pipeline (the pushgrasp_reference_pcl module) is loaded when the first PclSegmenter is
// made, not at start. Each test runs in its own process (gtest_discover_tests).

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <string_view>

#include "pushgrasp/reference/pcl_segmenter.h"
#include "testing/measure.h"
#include "testing/synthetic_scene.h"

namespace pushgrasp {
namespace {

using testing::Mapped;

TEST(PclSegmenterLoaderTest, PclIsMappedOnlyWhenAPclSegmenterIsMade) {
  EXPECT_FALSE(Mapped("libpcl_")) << "the program itself must not link PCL";
  testing::SyntheticSceneParams p;
  p.width = 160;
  p.height = 120;
  p.num_objects = 3;
  const testing::SyntheticScene scene = testing::MakeSyntheticScene(p);
  SegmentationResult organized, pcl;
  MakeSegmenter("organized", {})->Segment(scene.cloud_C, std::nullopt, &organized);
  EXPECT_FALSE(Mapped("libpushgrasp_reference_pcl"));
  EXPECT_FALSE(Mapped("libpcl_"));

  const auto segmenter = MakeSegmenter("pcl", {});
  EXPECT_EQ(segmenter->name(), "pcl");
  EXPECT_TRUE(Mapped("libpushgrasp_reference_pcl"));
  EXPECT_TRUE(Mapped("libpcl_segmentation"));
  segmenter->Segment(scene.cloud_C, std::nullopt, &pcl);
  EXPECT_EQ(pcl.status, SegmentationStatus::kOk);
  EXPECT_EQ(pcl.segments.size(), organized.segments.size());
}

// The concave split is off in `organized` by default, on in `organized-split` (and with the
// config switch), off in `organized-nosplit` whatever the config says.
TEST(MakeSegmenterTest, TheOrganizedVariantsSwitchTheConcaveSplit) {
  using Box = testing::SyntheticObject;
  testing::SyntheticSceneParams p;
  p.flying_fraction = 0.0;
  p.noise_sigma_m = 0.001;
  // Two boxes touching, tops 8 mm apart in height (the concave split test's first scene).
  p.objects = {Box{Box::Kind::kBox, {-0.04f, 0.0f}, 0.0f, {0.08f, 0.07f, 0.05f}},
               Box{Box::Kind::kBox, {0.04f, 0.0f}, 0.0f, {0.08f, 0.07f, 0.058f}}};
  const testing::SyntheticScene scene = testing::MakeSyntheticScene(p);
  const auto count = [&](std::string_view backend, bool enabled) {
    SegmentationParams params;
    params.convexity.enabled = enabled;
    SegmentationResult r;
    MakeSegmenter(backend, params)->Segment(scene.cloud_C, std::nullopt, &r);
    EXPECT_EQ(r.status, SegmentationStatus::kOk) << backend;
    return r.segments.size();
  };
  EXPECT_FALSE(SegmentationParams{}.convexity.enabled);
  EXPECT_EQ(count("organized", false), 1u);  // the pair joined, as the paper's clustering does
  EXPECT_GE(count("organized-split", false), 2u);
  EXPECT_GE(count("organized", true), 2u);
  EXPECT_EQ(count("organized-nosplit", true), 1u);
}

TEST(PclSegmenterLoaderTest, BadParamsThrowBeforeTheModuleIsLoaded) {
  SegmentationParams params;
  params.cluster.min_points = 0;
  EXPECT_THROW(PclSegmenter{params}, std::invalid_argument);
  EXPECT_FALSE(Mapped("libpushgrasp_reference_pcl"));
}

TEST(PclSegmenterLoaderTest, ErrorsInsideTheModuleReachTheCaller) {
  PclSegmenter segmenter;
  PointCloud bad;
  bad.width = 3;
  bad.height = 2;  // but no points
  SegmentationResult result;
  EXPECT_THROW(segmenter.Segment(bad, std::nullopt, &result), std::invalid_argument);
}

}  // namespace
}  // namespace pushgrasp
