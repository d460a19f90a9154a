#include "my_robot.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "pushgrasp/io/camera_info.h"
#include "pushgrasp/io/error.h"
#include "pushgrasp/io/image.h"
#include "pushgrasp/robot/skills.h"

namespace my_robot {

namespace fs = std::filesystem;
using pushgrasp::robot::CameraFrame;
using pushgrasp::robot::Pose2d;

std::vector<CameraFrame> ReadFrames(const fs::path& folder) {
  const std::string suffix = ".depth.png";
  std::vector<fs::path> depth_files;
  if (fs::is_directory(folder)) {
    for (const fs::directory_entry& e : fs::directory_iterator(folder)) {
      const std::string name = e.path().filename().string();
      if (name.size() > suffix.size() && name.ends_with(suffix)) depth_files.push_back(e.path());
    }
  }
  if (depth_files.empty()) {
    throw pushgrasp::IoError(folder.string() + ": no *" + suffix + " frames in this folder");
  }
  std::sort(depth_files.begin(), depth_files.end());
  std::vector<CameraFrame> frames;
  for (const fs::path& depth_file : depth_files) {
    const std::string stem = depth_file.string().substr(0, depth_file.string().size() - 10);
    const pushgrasp::CameraInfo info = pushgrasp::ReadCameraInfo(stem + ".camera.yaml");
    if (!info.X_WC) throw std::invalid_argument(stem + ".camera.yaml: X_WC is required");
    CameraFrame f;
    f.intrinsics = info.intrinsics;
    f.depth = pushgrasp::ReadDepthImage(depth_file, info.depth_scale);
    f.X_WC = *info.X_WC;
    frames.push_back(std::move(f));
  }
  return frames;
}

// ---------------------------------------------------------------------------------------------
Scene::Scene(const std::vector<CameraFrame>& frames, const pushgrasp::WorkspaceRegion& bed)
    : min_W_(bed.min_W),
      cols_(static_cast<int>(std::ceil((bed.max_W.x() - bed.min_W.x()) / kCell))),
      rows_(static_cast<int>(std::ceil((bed.max_W.y() - bed.min_W.y()) / kCell))),
      height_z_(static_cast<std::size_t>(cols_ * rows_), std::numeric_limits<double>::quiet_NaN()) {
  const auto median = [](std::vector<double>& v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  std::vector<std::vector<double>> in_cell(height_z_.size());
  std::vector<double> all;
  pushgrasp::PointCloud cloud_C;
  for (const CameraFrame& f : frames) {
    pushgrasp::DepthToCloud(f.depth, f.intrinsics, &cloud_C);
    for (const Eigen::Vector3f& p_C : cloud_C.points) {
      if (!p_C.allFinite()) continue;
      const Eigen::Vector3d p_W = f.X_WC * p_C.cast<double>();
      const int i = Index(p_W.x(), p_W.y());
      if (i < 0 || !bed.Contains(p_W)) continue;
      in_cell[static_cast<std::size_t>(i)].push_back(p_W.z());
      all.push_back(p_W.z());
    }
  }
  if (all.empty()) throw std::invalid_argument("Scene: no point of the frames on the bed");
  gravel_z_ = median(all);
  // The median of a cell ignores the depth noise's single-pixel spikes.
  for (std::size_t i = 0; i < in_cell.size(); ++i) {
    if (!in_cell[i].empty()) height_z_[i] = median(in_cell[i]);
  }
}

int Scene::Index(double x, double y) const {
  const int c = static_cast<int>(std::floor((x - min_W_.x()) / kCell));
  const int r = static_cast<int>(std::floor((y - min_W_.y()) / kCell));
  return c < 0 || r < 0 || c >= cols_ || r >= rows_ ? -1 : r * cols_ + c;
}

double Scene::SurfaceZ(const Eigen::Vector3d& p_W, double radius_m) const {
  double top = gravel_z_;
  for (double dy = -radius_m; dy <= radius_m; dy += kCell) {
    for (double dx = -radius_m; dx <= radius_m; dx += kCell) {
      if (dx * dx + dy * dy > radius_m * radius_m) continue;
      const int i = Index(p_W.x() + dx, p_W.y() + dy);
      if (i >= 0 && !std::isnan(height_z_[static_cast<std::size_t>(i)])) {
        top = std::max(top, height_z_[static_cast<std::size_t>(i)]);
      }
    }
  }
  return top;
}

void Scene::CarryAway(const Eigen::Vector3d& p_W) {
  carried_W_.push_back(p_W);
  for (int r = 0; r < rows_; ++r) {
    for (int c = 0; c < cols_; ++c) {
      double& z = height_z_[static_cast<std::size_t>(r * cols_ + c)];
      const Eigen::Vector3d cell(min_W_.x() + (c + 0.5) * kCell, min_W_.y() + (r + 0.5) * kCell,
                                 std::isnan(z) ? gravel_z_ : z);
      if (CarriedAway(cell)) z = gravel_z_;
    }
  }
}

bool Scene::CarriedAway(const Eigen::Vector3d& p_W) const {
  if (p_W.z() <= gravel_z_ + kAboveGravel) return false;
  return std::any_of(carried_W_.begin(), carried_W_.end(), [&](const Eigen::Vector3d& c) {
    return (p_W - c).head<2>().norm() <= kStoneRadius;
  });
}

// ---------------------------------------------------------------------------------------------
PlaybackCamera::PlaybackCamera(std::vector<CameraFrame> frames, const Scene* scene)
    : frames_(std::move(frames)), scene_(scene) {}

CameraFrame PlaybackCamera::Capture() {
  CameraFrame f = frames_[next_];
  next_ = (next_ + 1) % frames_.size();
  f.time_s = scene_->time_s;
  if (scene_->carried_away() == 0) return f;
  // Where a carried-off stone was, the ray now meets the gravel.
  const pushgrasp::CameraIntrinsics& K = f.intrinsics;
  for (int v = 0; v < f.depth.height; ++v) {
    for (int u = 0; u < f.depth.width; ++u) {
      float& z = f.depth.depth_m[static_cast<std::size_t>(v * f.depth.width + u)];
      if (!pushgrasp::IsValidDepth(z)) continue;
      const Eigen::Vector3d ray_W =
          f.X_WC.linear() * Eigen::Vector3d((u - K.cx) / K.fx, (v - K.cy) / K.fy, 1.0);
      if (!scene_->CarriedAway(f.X_WC.translation() + z * ray_W)) continue;
      z = static_cast<float>((scene_->gravel_z() - f.X_WC.translation().z()) / ray_W.z());
    }
  }
  return f;
}

bool StandInHead::LookAt(const Eigen::Vector3d& p_W) {
  target_W = p_W;
  scene_->time_s += 0.3;  // a real head blocks until it points there
  return true;
}

// ---------------------------------------------------------------------------------------------
namespace {

// Turns the tool's z axis to point at the floor (x stays, y flips).
Eigen::Matrix3d Down() { return Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal(); }

}  // namespace

pushgrasp::robot::JointLimits CartesianKinematics::Limits(ArmSide) const {
  constexpr double kPi = std::numbers::pi;
  pushgrasp::robot::JointLimits l;
  l.lower.resize(6);
  l.upper.resize(6);
  l.lower << -0.5, -0.9, 0.4, -1.0, -1.0, -1.5 * kPi;
  l.upper << 1.2, 0.9, 1.5, 1.0, 1.0, 1.5 * kPi;
  return l;
}

Eigen::Isometry3d CartesianKinematics::ToolPose(ArmSide, const Eigen::VectorXd& q) const {
  Eigen::Isometry3d X_BT = Eigen::Isometry3d::Identity();
  X_BT.translation() = q.head<3>();
  X_BT.linear() = (Eigen::AngleAxisd(q[5], Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(q[4], Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(q[3], Eigen::Vector3d::UnitX()))
                      .toRotationMatrix() *
                  Down();
  return X_BT;
}

pushgrasp::robot::IkResult CartesianKinematics::SolveIk(ArmSide side, const Eigen::Isometry3d& X_BT,
                                                        const Eigen::VectorXd& q_seed) const {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  const pushgrasp::robot::JointLimits limits = Limits(side);
  const Eigen::VectorXd seed = q_seed.size() == 6 ? q_seed : Eigen::VectorXd::Zero(6);
  const Eigen::Matrix3d R = X_BT.linear() * Down();  // Rz(yaw) Ry(pitch) Rx(roll)
  const double angles[3] = {std::atan2(R(2, 1), R(2, 2)), std::asin(std::clamp(-R(2, 0), -1., 1.)),
                            std::atan2(R(1, 0), R(0, 0))};
  pushgrasp::robot::IkResult ik;
  ik.q.resize(6);
  ik.q.head<3>() = X_BT.translation();
  for (int j = 0; j < 3; ++j) {
    // Of the angle's turns, the nearest the seed within the limits: no jump of a full turn
    // between two control ticks.
    const int i = 3 + j;
    const double nearest = angles[j] + kTwoPi * std::round((seed[i] - angles[j]) / kTwoPi);
    ik.q[i] = nearest;
    for (const double a : {nearest, nearest - kTwoPi, nearest + kTwoPi}) {
      if (a >= limits.lower[i] && a <= limits.upper[i]) {
        ik.q[i] = a;
        break;
      }
    }
  }
  const Eigen::Isometry3d X_reached = ToolPose(side, ik.q);
  ik.position_error_m = pushgrasp::robot::PositionError(X_reached, X_BT);
  ik.orientation_error_rad = pushgrasp::robot::OrientationError(X_reached, X_BT);
  ik.iterations = 1;
  ik.reachable =
      ik.position_error_m < 1e-6 && ik.orientation_error_rad < 1e-6 && limits.Contains(ik.q);
  return ik;
}

CartesianArm::CartesianArm(ArmSide side, const CartesianKinematics* kinematics, Scene* scene,
                           const Eigen::VectorXd& q0)
    : side_(side), kinematics_(kinematics), scene_(scene), q_(q0) {}

void CartesianArm::Servo(const Eigen::VectorXd& q, double dt_s) {
  if (q.size() != 6 || !(dt_s > 0)) throw std::invalid_argument("Servo: q of 6 and dt_s > 0");
  const pushgrasp::robot::JointLimits l = kinematics_->Limits(side_);
  const Eigen::VectorXd q_new = q.cwiseMax(l.lower).cwiseMin(l.upper);
  last_step_B_ = q_new.head<3>() - q_.head<3>();
  q_ = q_new;
  scene_->time_s += dt_s;
}

bool OdometryBase::MoveTo(const Pose2d& X_WB) {
  constexpr double kSpeed = 0.25;  // m/s
  scene_->time_s += std::hypot(X_WB.x_m - pose_.x_m, X_WB.y_m - pose_.y_m) / kSpeed;
  pose_ = X_WB;
  return true;
}

// ---------------------------------------------------------------------------------------------
StandInHand::StandInHand(Scene* scene, const pushgrasp::robot::Robot* robot)
    : scene_(scene), robot_(robot) {}

void StandInHand::CommandClosure(double closure) {
  constexpr double kGripAt = 0.5, kReleaseAt = 0.3;  // closure
  constexpr double kReach = 0.03;                    // m, around the point the fingers close on
  constexpr double kStandsOut = 0.015;  // m above the gravel: a stone, not the gravel's bumps
  closure_ = std::clamp(closure, 0.0, 1.0);
  const Eigen::Vector3d p_W =
      pushgrasp::robot::MeasuredToolPose(*robot_, ArmSide::kRight).translation();
  if (!holding_ && closure_ >= kGripAt) {
    // The fingers wrap a stone when one stands out of the gravel within their reach and the
    // point they close on is down beside it.
    const double top = scene_->SurfaceZ(p_W, kReach), gravel = scene_->gravel_z();
    holding_ = top > gravel + kStandsOut && p_W.z() < top && p_W.z() > gravel - 0.05;
    picked_W_ = p_W;
  } else if (holding_ && closure_ < kReleaseAt) {
    holding_ = false;
    // Let go away from where it was picked: the stone went into the container.
    if ((p_W - picked_W_).head<2>().norm() > 0.1) scene_->CarryAway(picked_W_);
  }
}

Eigen::VectorXd StandInHand::FingerAngles() const {
  constexpr double kBlockedAt = 0.5;  // closure where a held stone stops the fingers
  return Eigen::VectorXd::Constant(
      6, kClosedRad * (holding_ ? std::min(closure_, kBlockedAt) : closure_));
}

WristFt::WristFt(ArmSide side, const Scene* scene, const CartesianArm* arm,
                 const pushgrasp::robot::Robot* robot, const StandInHand* hand)
    : side_(side), scene_(scene), arm_(arm), robot_(robot), hand_(hand) {}

pushgrasp::robot::Wrench WristFt::Read() const {
  constexpr double kHandWeightN = 11.8, kRodWeightN = 4.9;
  constexpr double kFingertipRadius = 0.015, kRodRadius = 0.012;  // m
  const bool is_hand = side_ == ArmSide::kRight;
  const Eigen::Isometry3d X_WT = pushgrasp::robot::MeasuredToolPose(*robot_, side_);
  const Eigen::Vector3d& tip_W = X_WT.translation();
  Eigen::Vector3d f_W(0.0, 0.0, -(is_hand ? kHandWeightN : kRodWeightN));
  if (is_hand && hand_->holding()) f_W.z() -= StandInHand::kStoneWeightN;
  const double depth_m =
      scene_->SurfaceZ(tip_W, is_hand ? kFingertipRadius : kRodRadius) - tip_W.z();
  if (depth_m > 0 && is_hand) f_W.z() += kStiffnessNpm * depth_m;
  if (depth_m > 0 && !is_hand) {
    const Eigen::Vector3d step_W =
        robot_->base->Odometry().ToIsometry().linear() * arm_->last_step_B();
    const Eigen::Vector3d along(step_W.x(), step_W.y(), 0.0);
    if (along.norm() > 1e-9) f_W -= std::min(kStiffnessNpm * depth_m, kSlideN) * along.normalized();
  }
  pushgrasp::robot::Wrench w;
  w.force_N = X_WT.linear().transpose() * f_W;
  return w;
}

// ---------------------------------------------------------------------------------------------
namespace {

Eigen::VectorXd ArmPose(double x, double y, double z) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  q.head<3>() << x, y, z;
  return q;
}

// Out of the camera's view, beside the base.
Eigen::VectorXd SafePose(ArmSide side) {
  return ArmPose(0.15, side == ArmSide::kRight ? -0.5 : 0.5, 1.0);
}

}  // namespace

MyRobot::MyRobot(const fs::path& frames_folder, const pushgrasp::WorkspaceRegion& bed)
    : MyRobot(ReadFrames(frames_folder), bed) {}

MyRobot::MyRobot(std::vector<CameraFrame> frames, const pushgrasp::WorkspaceRegion& bed)
    : scene_(frames, bed),
      camera_(std::move(frames), &scene_),
      head_(&scene_),
      left_arm_(ArmSide::kLeft, &kinematics_, &scene_, SafePose(ArmSide::kLeft)),
      right_arm_(ArmSide::kRight, &kinematics_, &scene_, SafePose(ArmSide::kRight)),
      base_(&scene_),
      hand_(&scene_, &robot_),
      left_ft_(ArmSide::kLeft, &scene_, &left_arm_, &robot_, &hand_),
      right_ft_(ArmSide::kRight, &scene_, &right_arm_, &robot_, &hand_),
      clock_(&scene_),
      robot_{&camera_,   &head_, &left_arm_, &right_arm_,  &left_ft_,
             &right_ft_, &hand_, &base_,     &kinematics_, &clock_} {}

pushgrasp::WorkspaceRegion RecordedBed() {
  pushgrasp::WorkspaceRegion bed;
  bed.min_W = {0.47, -0.38};
  bed.max_W = {1.03, 0.38};
  bed.floor_z_W = 0.75;
  return bed;
}

pushgrasp::robot::CollectionParams MyCollectionParams(const MyRobot& robot,
                                                      const pushgrasp::WorkspaceRegion& bed) {
  pushgrasp::robot::CollectionParams p;
  const Eigen::Vector2d centre = 0.5 * (bed.min_W + bed.max_W);
  p.pipeline.workspace_centre_W = {centre.x(), centre.y(), bed.floor_z_W};
  p.pipeline.push_area_W = Eigen::AlignedBox2d(bed.min_W, bed.max_W);
  p.workspace = bed;
  p.views = {{robot.robot().base->Odometry(), p.pipeline.workspace_centre_W}};
  p.pipeline.num_views = 1;
  // In front, above the bed's walls, then out of the camera's view.
  p.safe_right = {ArmPose(0.4, -0.3, 0.95), SafePose(ArmSide::kRight), 1.0};
  p.safe_left = {ArmPose(0.4, 0.3, 0.95), SafePose(ArmSide::kLeft), 1.0};
  // Beside the right shoulder, behind it, then down over the container on the base's back.
  p.carry_path_B.clear();
  for (const Eigen::Vector3d& p_B :
       {Eigen::Vector3d(0.15, -0.5, 1.1), Eigen::Vector3d(-0.15, -0.5, 1.1),
        Eigen::Vector3d(-0.25, -0.3, 1.0)}) {
    p.carry_path_B.push_back(pushgrasp::robot::RodPose(p_B, Eigen::Vector3d::UnitX()));
  }
  p.frame_period_s = 1.0 / 15.0;  // the camera's frame rate
  return p;
}

}  // namespace my_robot
