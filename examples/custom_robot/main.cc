// The README's "On a real robot" integration, compiled: the stand-in robot of my_robot.h runs
// pushgrasp's collection loop (perceive, decide, grasp or push, report, repeat) on the recorded
// depth frames of a folder and prints what it decided.
//
//   custom_robot [FRAMES_FOLDER [MAX_ACTIONS]]     (default: frames/ beside this file, 12)

#include <cstdio>
#include <exception>
#include <string>

#include "my_robot.h"
#include "pushgrasp/core/perception/organized_segmenter.h"
#include "pushgrasp/robot/collection.h"

namespace {

using pushgrasp::ActionType;
using pushgrasp::GraspReport;
using pushgrasp::PushReport;
namespace robot = pushgrasp::robot;

// Prints every decision and how its action went.
class PrintDecisions final : public robot::CollectionObserver {
 public:
  void OnFrame(const robot::CameraFrame&, const pushgrasp::PointCloud&,
               const pushgrasp::SegmentationResult& s, const pushgrasp::GraspResult& g) override {
    segments_ = static_cast<int>(s.segments.size());
    hypotheses_ = static_cast<int>(g.hypotheses.size());
  }
  void OnDecision(int action, const pushgrasp::Decision& d, const pushgrasp::PipelineState&,
                  double ms) override {
    std::printf("decision %d: %s (last frame: %d segments, %d grasp hypotheses; %.1f ms)\n", action,
                std::string(ToString(d.type)).c_str(), segments_, hypotheses_, ms);
    if (d.type == ActionType::kGrasp) {
      const Eigen::Vector3f p_W = d.grasp.X_FG.translation();
      std::printf("  grasp at (%.3f, %.3f, %.3f) m in W, opening %.3f m\n", p_W.x(), p_W.y(),
                  p_W.z(), d.grasp.opening_m);
    } else if (d.type == ActionType::kPush) {
      std::printf("  %s push from (%.3f, %.3f) to (%.3f, %.3f) m in W\n",
                  std::string(ToString(d.push.kind)).c_str(), d.push.start_W.x(),
                  d.push.start_W.y(), d.push.end_W.x(), d.push.end_W.y());
    }
    std::printf("  because: %s\n", d.reason.c_str());
  }
  void OnGrasp(int, const robot::GraspSkillResult& g, const robot::TransportResult* t,
               GraspReport report) override {
    std::printf("  -> grasp %s (load %.2f N), transport %s: %s\n",
                std::string(robot::ToString(g.outcome)).c_str(), g.load_N,
                t ? std::string(robot::ToString(t->outcome)).c_str() : "none",
                report == GraspReport::kCollected ? "collected" : "failed");
  }
  void OnPush(int, const robot::PushResult& p, PushReport) override {
    std::printf("  -> push %s, %.3f m, max force %.1f N\n",
                std::string(robot::ToString(p.outcome)).c_str(), p.pushed_m, p.max_force_N);
  }

 private:
  int segments_ = 0, hypotheses_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string folder = argc > 1 ? argv[1] : CUSTOM_ROBOT_FRAMES_DIR;
    const int max_actions = argc > 2 ? std::stoi(argv[2]) : 12;

    // The robot, and what the loop must know about it (robot/README.md, "CollectionParams").
    const pushgrasp::WorkspaceRegion bed = my_robot::RecordedBed();
    my_robot::MyRobot my_robot(folder, bed);
    robot::CollectionParams params = my_robot::MyCollectionParams(my_robot, bed);
    params.pipeline.max_actions = max_actions;

    pushgrasp::OrganizedSegmenter segmenter;  // S1 with the paper's parameters
    PrintDecisions printer;
    const robot::CollectionResult r =
        robot::RunCollection(my_robot.robot(), segmenter, params, &printer);

    std::printf("stop: %s (%s)\n", std::string(ToString(r.stop)).c_str(), r.stop_detail.c_str());
    std::printf(
        "%d actions: %d grasps (%d failed), %d pushes (%d failed); %d collected; %d frames, "
        "%.1f s of robot time\n",
        r.counts.actions, r.counts.grasps, r.counts.grasp_failures, r.counts.pushes,
        r.counts.push_failures, r.counts.samples, r.frames, my_robot.scene().time_s);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "custom_robot: %s\n", e.what());
    return 1;
  }
}
