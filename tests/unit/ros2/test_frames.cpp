#include <cstring>

#include <gtest/gtest.h>

#include "graspd/ros2/frame_assembler.hpp"
#include "graspd/ros2/names.hpp"

namespace graspd::ros2 {
namespace {

using Clock = FrameAssembler::Clock;

ImageMessage depth_image(uint32_t width, uint32_t height, Stamp stamp, const std::string& encoding = "16UC1") {
  ImageMessage m;
  m.stamp = stamp;
  m.frame_id = "camera_depth_optical_frame";
  m.width = width;
  m.height = height;
  m.encoding = encoding;
  const uint32_t bpp = encoding == "32FC1" ? 4 : 2;
  m.step = width * bpp;
  m.data.assign(static_cast<size_t>(m.step) * height, 0);
  for (size_t i = 0; i < m.data.size(); i += bpp) m.data[i] = static_cast<uint8_t>(i / bpp);  // low byte first
  return m;
}

CameraInfoMessage camera_info(uint32_t width, uint32_t height, Stamp stamp) {
  CameraInfoMessage c;
  c.stamp = stamp;
  c.frame_id = "camera_depth_optical_frame";
  c.width = width;
  c.height = height;
  c.distortion_model = "plumb_bob";
  c.d = {0, 0, 0, 0, 0};
  const double k[9] = {100, 0, width / 2.0, 0, 100, height / 2.0, 0, 0, 1};
  std::copy(k, k + 9, c.k);
  return c;
}

TEST(Ros2Names, RosTopicsTravelUnderRt) {
  EXPECT_EQ(dds_topic("/camera/depth/image_rect_raw"), "rt/camera/depth/image_rect_raw");
  EXPECT_EQ(dds_topic("graspd/grasp_poses"), "rt/graspd/grasp_poses");
}

TEST(Ros2DepthFrame, CarriesTheImageIntrinsicsAndPose) {
  const Stamp stamp{1700000000, 123456789};
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.1, 0.2, 1.3);
  auto frame = to_depth_frame(depth_image(8, 6, stamp), camera_info(8, 6, stamp), T, 42, "rt/cam");
  ASSERT_TRUE(frame) << frame.error().message;
  const auto f = frame->sample();
  EXPECT_EQ(f.request_id, 42u);
  EXPECT_EQ(f.header.stamp.sec, stamp.sec);
  EXPECT_EQ(f.header.stamp.nanosec, stamp.nanosec);
  EXPECT_STREQ(f.header.frame_id, "camera_depth_optical_frame");
  EXPECT_STREQ(f.stream_id, "rt/cam");
  EXPECT_STREQ(f.encoding, "16UC1");
  EXPECT_EQ(f.width, 8u);
  EXPECT_EQ(f.step, 16u);
  EXPECT_EQ(f.data._length, 96u);
  EXPECT_DOUBLE_EQ(f.camera.k[0], 100);
  EXPECT_DOUBLE_EQ(f.T_base_camera[11], 1.3);
  EXPECT_STREQ(f.camera.distortion_model, "") << "all-zero coefficients = no distortion";
  EXPECT_EQ(f.camera.d._length, 0u);
  EXPECT_EQ(f.target.kind, graspd_v1_TARGET_NONE);
}

TEST(Ros2DepthFrame, SwapsBigEndianImages) {
  auto image = depth_image(4, 2, {}, "16UC1");
  image.is_bigendian = 1;
  std::swap(image.data[0], image.data[1]);
  image.data[0] = 0x12;
  image.data[1] = 0x34;  // big-endian 0x1234
  auto frame = to_depth_frame(image, camera_info(4, 2, {}), Eigen::Isometry3d::Identity(), 1, "");
  ASSERT_TRUE(frame);
  uint16_t first = 0;
  std::memcpy(&first, frame->data.data(), 2);
  EXPECT_EQ(first, 0x1234);
  EXPECT_EQ(frame->sample().is_bigendian, 0);
}

TEST(Ros2DepthFrame, RefusesWhatItCannotUseAndSaysWhy) {
  const auto I = Eigen::Isometry3d::Identity();
  auto expect_problem = [&](ImageMessage image, CameraInfoMessage info, InputProblem problem, const char* words) {
    auto frame = to_depth_frame(std::move(image), info, I, 1, "");
    ASSERT_FALSE(frame);
    EXPECT_EQ(frame.error().problem, problem) << frame.error().message;
    EXPECT_NE(frame.error().message.find(words), std::string::npos) << frame.error().message;
  };
  expect_problem(depth_image(8, 6, {}, "rgb8"), camera_info(8, 6, {}), InputProblem::UnsupportedEncoding, "rgb8");
  expect_problem(depth_image(8, 6, {}), camera_info(16, 12, {}), InputProblem::SizeMismatch, "camera_info is 16x12");
  auto short_data = depth_image(8, 6, {});
  short_data.data.resize(10);
  expect_problem(short_data, camera_info(8, 6, {}), InputProblem::SizeMismatch, "10 bytes");
  auto narrow_step = depth_image(8, 6, {});
  narrow_step.step = 8;
  expect_problem(narrow_step, camera_info(8, 6, {}), InputProblem::SizeMismatch, "step 8");
  auto binned = camera_info(8, 6, {});
  binned.binning_x = 2;
  expect_problem(depth_image(8, 6, {}), binned, InputProblem::InvalidCameraInfo, "binning");
  auto uncalibrated = camera_info(8, 6, {});
  uncalibrated.k[0] = 0;
  expect_problem(depth_image(8, 6, {}), uncalibrated, InputProblem::InvalidCameraInfo, "fx = 0");
}

TEST(Ros2Results, PoseArrayAndGraspArrayCarryTheResultBestFirst) {
  graspd_v1_Grasp g[2]{};
  g[0].pose_base = {{0.5, 0.1, 0.7}, {0, 0, 0, 1}};
  g[0].width = 0.04;
  g[0].confidence = 0.9;
  g[0].contact_base = {0.48, 0.1, 0.7};
  g[0].pixel_u = 320;
  g[0].pixel_v = 240;
  g[0].collision_free = true;
  g[1].pose_base = {{0.6, 0.2, 0.7}, {1, 0, 0, 0}};
  graspd_v3_GraspResult r{};
  r.header.stamp = {5, 6};
  r.status = graspd_v2_STATUS_OK;
  wire::lend(r.grasps, g, 2);

  const auto poses = to_pose_array(r, "base_link");
  const auto p = poses.sample();
  EXPECT_STREQ(p.header.frame_id, "base_link");
  EXPECT_EQ(p.header.stamp.sec, 5);
  ASSERT_EQ(p.poses._length, 2u);
  EXPECT_DOUBLE_EQ(p.poses._buffer[0].position.x, 0.5);
  EXPECT_DOUBLE_EQ(p.poses._buffer[1].orientation.x, 1);

  const auto grasps = to_grasp_array(r, "base_link");
  const auto a = grasps.sample();
  EXPECT_EQ(a.status, graspd_msgs_msg_dds__GraspArray_Constants_STATUS_OK);
  ASSERT_EQ(a.grasps._length, 2u);
  EXPECT_DOUBLE_EQ(a.grasps._buffer[0].width, 0.04);
  EXPECT_DOUBLE_EQ(a.grasps._buffer[0].contact.x, 0.48);
  EXPECT_EQ(a.grasps._buffer[0].pixel_v, 240u);
  EXPECT_TRUE(a.grasps._buffer[0].collision_free);

  r.status = graspd_v2_STATUS_WORKER_FAILED;
  EXPECT_EQ(to_grasp_array(r, "base_link").status, graspd_msgs_msg_dds__GraspArray_Constants_STATUS_WORKER_FAILED);
  // GraspArray's constants are published and have no "skipped": a skipped image is unavailable there.
  r.status = graspd_v2_STATUS_SKIPPED;
  EXPECT_EQ(to_grasp_array(r, "base_link").status, graspd_msgs_msg_dds__GraspArray_Constants_STATUS_UNAVAILABLE);
}

// Arm plans become a graspd_msgs/ArmPlanArray: status constants, the trajectories as
// trajectory_msgs/JointTrajectory with time_from_start split into seconds and nanoseconds, and a
// sample whose memory survives the message being moved.
TEST(Ros2Messages, ArmPlansBecomeJointTrajectories) {
  const std::vector<std::string> names{"j1", "j2"};
  std::vector<char*> name_ptrs;
  for (const auto& n : names) name_ptrs.push_back(wire::lend(n));
  const std::vector<double> q0{0.0, 0.5}, q1{0.25, 1.0}, v0{0.0, 0.0}, v1{0.1, 0.2};
  graspd_v1_TrajectoryPoint points[2]{};
  points[0].time_from_start = 0;
  wire::lend(points[0].positions, q0);
  wire::lend(points[0].velocities, v0);
  points[1].time_from_start = 1.25;
  wire::lend(points[1].positions, q1);
  wire::lend(points[1].velocities, v1);
  graspd_v1_ArmPlan plan[2]{};
  plan[0].grasp_index = 3;
  plan[0].status = graspd_v1_ARM_PLANNED;
  for (auto* t : {&plan[0].to_pregrasp, &plan[0].approach, &plan[0].lift}) {
    wire::lend(t->joint_names, name_ptrs);
    wire::lend(t->points, points, 2);
  }
  const std::string why = "no IK solution at the grasp pose", robot = "tiago_like.yaml";
  plan[1].grasp_index = 0;
  plan[1].status = graspd_v1_ARM_NO_IK;
  plan[1].reason = wire::lend(why);
  graspd_v1_ArmPlanResult r{};
  r.header.stamp = {7, 8};
  r.robot = wire::lend(robot);
  wire::lend(r.joint_names, name_ptrs);
  wire::lend(r.start, q0);
  wire::lend(r.plans, plan, 2);

  std::vector<ArmPlanArrayMessage> kept;
  kept.push_back(to_arm_plan_array(r, "base_link"));
  kept.emplace_back();  // moves the first message
  const auto a = kept.front().sample();
  EXPECT_STREQ(a.header.frame_id, "base_link");
  EXPECT_EQ(a.header.stamp.nanosec, 8u);
  EXPECT_STREQ(a.robot, "tiago_like.yaml");
  ASSERT_EQ(a.joint_names._length, 2u);
  EXPECT_STREQ(a.joint_names._buffer[1], "j2");
  ASSERT_EQ(a.plans._length, 2u);
  const auto& planned = a.plans._buffer[0];
  EXPECT_EQ(planned.grasp_index, 3u);
  EXPECT_EQ(planned.status, graspd_msgs_msg_dds__ArmPlan_Constants_STATUS_PLANNED);
  for (const auto* t : {&planned.to_pregrasp, &planned.approach, &planned.lift}) {
    EXPECT_STREQ(t->header.frame_id, "base_link");
    ASSERT_EQ(t->joint_names._length, 2u);
    EXPECT_STREQ(t->joint_names._buffer[0], "j1");
    ASSERT_EQ(t->points._length, 2u);
    EXPECT_EQ(t->points._buffer[1].time_from_start.sec, 1);
    EXPECT_EQ(t->points._buffer[1].time_from_start.nanosec, 250000000u);
    ASSERT_EQ(t->points._buffer[1].positions._length, 2u);
    EXPECT_DOUBLE_EQ(t->points._buffer[1].positions._buffer[1], 1.0);
    EXPECT_DOUBLE_EQ(t->points._buffer[1].velocities._buffer[0], 0.1);
    EXPECT_EQ(t->points._buffer[1].accelerations._length, 0u);
  }
  EXPECT_EQ(a.plans._buffer[1].status, graspd_msgs_msg_dds__ArmPlan_Constants_STATUS_NO_IK);
  EXPECT_STREQ(a.plans._buffer[1].reason, "no IK solution at the grasp pose");
  EXPECT_EQ(a.plans._buffer[1].approach.points._length, 0u);
}

class Assembler : public ::testing::Test {
 protected:
  Assembler() {
    config.base_frame = "base_link";
    config.wait_s = 0.5;
    config.pair_tolerance_s = 0.005;
  }
  void static_camera(FrameAssembler& a, double z) {
    geometry_msgs_msg_dds__TransformStamped_ ts{};
    ts.header.frame_id = wire::lend(base);
    ts.child_frame_id = wire::lend(camera);
    ts.transform.translation = {0, 0, z};
    ts.transform.rotation = {0, 0, 0, 1};
    tf2_msgs_msg_dds__TFMessage_ m{};
    wire::lend(m.transforms, &ts, 1);
    EXPECT_EQ(a.add_transforms(m, true), 1u);
  }
  Ros2Config config;
  std::string base = "base_link", camera = "camera_depth_optical_frame";
  const Clock::time_point t0 = Clock::now();
  std::vector<FrameAssembler::Ready> ready;
  std::vector<FrameAssembler::Rejected> rejected;
};

TEST_F(Assembler, PairsAnImageWithTheCameraInfoOfItsStampAndItsTransform) {
  FrameAssembler a(config);
  static_camera(a, 1.2);
  a.add_camera_info(camera_info(8, 6, {10, 0}));
  a.add_camera_info(camera_info(8, 6, {10, 33000000}));
  EXPECT_FALSE(a.add_image(depth_image(8, 6, {10, 34000000}), t0));
  a.poll(t0, ready, rejected);
  ASSERT_EQ(ready.size(), 1u);
  EXPECT_TRUE(rejected.empty());
  EXPECT_EQ(ready[0].info.stamp, (Stamp{10, 33000000})) << "the nearest camera_info within the tolerance";
  EXPECT_NEAR(ready[0].T_base_camera.translation().z(), 1.2, 1e-12);
  EXPECT_EQ(a.waiting(), 0u);
}

TEST_F(Assembler, AnImageWaitsForItsCameraInfoThenIsRejected) {
  FrameAssembler a(config);
  static_camera(a, 1.0);
  a.add_camera_info(camera_info(8, 6, {10, 0}));
  ASSERT_FALSE(a.add_image(depth_image(8, 6, {11, 0}), t0));
  ASSERT_FALSE(a.add_image(depth_image(8, 6, {12, 0}), t0));
  a.poll(t0 + std::chrono::milliseconds(100), ready, rejected);
  EXPECT_TRUE(ready.empty());
  EXPECT_TRUE(rejected.empty()) << "still within ros2.wait_s";
  a.add_camera_info(camera_info(8, 6, {12, 0}));  // the second one's arrives late, in time
  a.poll(t0 + std::chrono::milliseconds(600), ready, rejected);
  ASSERT_EQ(ready.size(), 1u);
  EXPECT_EQ(ready[0].image.stamp, (Stamp{12, 0}));
  ASSERT_EQ(rejected.size(), 1u);
  EXPECT_EQ(rejected[0].stamp, (Stamp{11, 0}));
  EXPECT_EQ(rejected[0].error.problem, InputProblem::NoCameraInfo);
  EXPECT_NE(rejected[0].error.message.find("no camera_info within"), std::string::npos) << rejected[0].error.message;
}

TEST_F(Assembler, WithoutTheTransformTheImageIsRejectedAndTheNextOneServed) {
  FrameAssembler a(config);
  a.add_camera_info(camera_info(8, 6, {1, 0}));
  ASSERT_FALSE(a.add_image(depth_image(8, 6, {1, 0}), t0));
  a.poll(t0 + std::chrono::seconds(1), ready, rejected);
  ASSERT_EQ(rejected.size(), 1u);
  EXPECT_EQ(rejected[0].error.problem, InputProblem::NoTransform);
  EXPECT_NE(rejected[0].error.message.find("base_link <- camera_depth_optical_frame"), std::string::npos)
      << rejected[0].error.message;

  static_camera(a, 0.9);
  a.add_camera_info(camera_info(8, 6, {2, 0}));
  ASSERT_FALSE(a.add_image(depth_image(8, 6, {2, 0}), t0 + std::chrono::seconds(1)));
  a.poll(t0 + std::chrono::seconds(1), ready, rejected);
  EXPECT_EQ(ready.size(), 1u);
}

TEST_F(Assembler, AFixedPoseFromConfigNeedsNoTf) {
  config.T_base_camera = {1, 0, 0, 0.5, 0, 1, 0, 0, 0, 0, 1, 1.5, 0, 0, 0, 1};
  FrameAssembler a(config);
  a.add_camera_info(camera_info(8, 6, {1, 0}));
  ASSERT_FALSE(a.add_image(depth_image(8, 6, {1, 0}, "32FC1"), t0));
  a.poll(t0, ready, rejected);
  ASSERT_EQ(ready.size(), 1u);
  EXPECT_TRUE(ready[0].T_base_camera.translation().isApprox(Eigen::Vector3d(0.5, 0, 1.5)));
}

TEST_F(Assembler, AnUnsupportedEncodingIsRejectedAtOnce) {
  FrameAssembler a(config);
  auto rejected_now = a.add_image(depth_image(8, 6, {1, 0}, "mono8"), t0);
  ASSERT_TRUE(rejected_now);
  EXPECT_EQ(rejected_now->error.problem, InputProblem::UnsupportedEncoding);
  EXPECT_EQ(a.waiting(), 0u);
}

}  // namespace
}  // namespace graspd::ros2
