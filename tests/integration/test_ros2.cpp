// graspd's ROS 2 front end as a ROS 2 camera driver sees it: sensor_msgs Image + CameraInfo and
// TF on rt/ topics in, geometry_msgs PoseArray and graspd_msgs GraspArray out. The camera
// (client::Ros2Camera) writes the ROS 2 wire types of idl/ros2.idl with a real Cyclone
// participant, the way rmw_cyclonedds would.
#include <cmath>
#include <fstream>
#include <limits>

#include <gtest/gtest.h>

#include "daemon_fixture.hpp"
#include "graspd/client/ros2_camera.hpp"
#include "graspd/common/dds.hpp"
#include "graspd/common/wire.hpp"
#include "graspd/config/config.hpp"
#include "graspd/testing/scenes.hpp"

namespace graspd::integration {
namespace {

using Clock = std::chrono::steady_clock;

constexpr const char* kBase = "base_link";

std::string ros2_config(const std::string& extra = "") {
  const std::string path = ::testing::TempDir() + "/graspd-ros2-" + std::to_string(getpid()) + ".yaml";
  std::ofstream(path) << "ros2:\n  enabled: true\n  base_frame: " << kBase << "\n  wait_s: 0.3\n" << extra;
  return path;
}

/// Polls the status until pred holds (the daemon publishes it every status period).
template <class Pred>
std::optional<formats::StatusInfo> status_when(client::Client& c, Pred pred, std::chrono::seconds timeout) {
  std::optional<formats::StatusInfo> found;
  eventually(
      [&] {
        auto s = c.status(std::chrono::seconds(2), true);
        if (s && s->ros2 && pred(*s)) found = *s;
        return found.has_value();
      },
      timeout);
  return found;
}

/// Publishes a shot and waits for graspd's answer. Image and camera_info are best effort: the
/// first samples after matching can be lost before graspd's reader has matched the writer. When
/// graspd answers "no camera_info" for a shot that carried one, both of its camera_infos were
/// lost on the way, and the shot is sent again under the next stamp (at most 3 times).
client::Ros2Camera::Answer shoot(client::Ros2Camera& camera, client::Ros2Camera::Shot& shot,
                                 std::chrono::seconds timeout) {
  client::Ros2Camera::Answer a;
  for (int attempt = 0; attempt < 3; ++attempt) {
    camera.publish(shot);
    a = camera.await(shot, timeout);
    const bool info_lost = shot.with_info && a.message.find("no camera_info within") != std::string::npos;
    if (!info_lost) break;
    ++shot.stamp.nanosec;
  }
  return a;
}

class Ros2FrontEnd : public DaemonTest {};

TEST_F(Ros2FrontEnd, ARos2CameraGetsTheGraspsTheNativeTopicGives) {
  start(117, {"--config", ros2_config()});
  const auto req = testing::make_request(testing::named_scene("box"), {});
  auto native = client().request(req, std::chrono::seconds(30));
  ASSERT_TRUE(native) << native.error();
  ASSERT_TRUE(native->ok) << native->message;
  ASSERT_FALSE(native->grasps.empty());

  client::Ros2Camera camera(117);
  ASSERT_TRUE(camera.wait_connected(std::chrono::seconds(20))) << "graspd did not match the ROS 2 topics";
  camera.broadcast(req.camera.T_base_camera, /*is_static=*/true);
  client::Ros2Camera::Shot shot{req.depth, req.camera, {1700000000, 250000000}};
  const auto answer = shoot(camera, shot, std::chrono::seconds(30));
  ASSERT_TRUE(answer.status) << "no GraspArray for the image";
  ASSERT_EQ(*answer.status, graspd_msgs_msg_dds__GraspArray_Constants_STATUS_OK) << answer.message;
  EXPECT_EQ(answer.poses_frame, kBase);
  ASSERT_EQ(answer.poses.size(), native->grasps.size());
  EXPECT_EQ(answer.grasps, native->grasps.size());
  for (size_t i = 0; i < answer.poses.size(); ++i) {
    EXPECT_TRUE(answer.poses[i].matrix().isApprox(native->grasps[i].T_base_grasp.matrix(), 1e-6))
        << "grasp " << i << "\nROS 2:\n" << answer.poses[i].matrix() << "\nnative:\n"
        << native->grasps[i].T_base_grasp.matrix();
  }

  auto s = status_when(client(), [](const formats::StatusInfo& st) { return st.ros2->images_served >= 1; },
                       std::chrono::seconds(10));
  ASSERT_TRUE(s);
  EXPECT_EQ(s->ros2->image_topic, "rt/camera/depth/image_rect_raw");
  EXPECT_EQ(s->ros2->transform_source, "tf");
  EXPECT_GE(s->ros2->transforms_received, 1u);
  EXPECT_EQ(s->ros2->no_transform, 0u);

  // A burst faster than graspd serves: the newest image is served, the ones it replaced while
  // the pipeline was full are counted, and every image read is accounted for. (Best-effort
  // samples may be dropped on the way, so the counts are those graspd read.)
  const uint64_t received_before = s->ros2->images_received, skipped_before = s->ros2->skipped_busy;
  client::Ros2Camera::Shot burst = shot;
  for (uint32_t i = 1; i <= 6; ++i) {
    burst.stamp = {1700000001, i};
    camera.publish(burst);
  }
  const auto last = camera.await(burst, std::chrono::seconds(30));
  ASSERT_TRUE(last.status) << "the newest image of the burst was not answered";
  EXPECT_EQ(*last.status, graspd_msgs_msg_dds__GraspArray_Constants_STATUS_OK) << last.message;
  s = status_when(
      client(),
      [](const formats::StatusInfo& st) {
        const auto& r = *st.ros2;
        const uint64_t refused =
            r.no_camera_info + r.no_transform + r.unsupported_encoding + r.size_mismatch + r.invalid_camera_info;
        return r.images_received == r.images_served + r.skipped_busy + refused &&
               r.results_published == r.images_served + refused;
      },
      std::chrono::seconds(10));
  ASSERT_TRUE(s) << "images read by graspd are not all accounted for";
  const uint64_t burst_read = s->ros2->images_received - received_before;
  EXPECT_GE(burst_read, 1u);
  // Three or more read within the ~35 ms the first one takes: at least one was replaced.
  if (burst_read >= 3) {
    EXPECT_GE(s->ros2->skipped_busy - skipped_before, 1u) << burst_read << " read";
  }
}

TEST_F(Ros2FrontEnd, BadInputIsCountedAnsweredAndTheNextGoodImageIsServed) {
  start(118, {"--config", ros2_config()});
  const auto req = testing::make_request(testing::named_scene("box"), {});
  client::Ros2Camera camera(118);
  ASSERT_TRUE(camera.wait_connected(std::chrono::seconds(20)));
  const uint8_t kInvalid = graspd_msgs_msg_dds__GraspArray_Constants_STATUS_INVALID_INPUT;

  // No transform yet: answered after ros2.wait_s.
  client::Ros2Camera::Shot no_tf{req.depth, req.camera, {100, 0}};
  auto a = shoot(camera, no_tf, std::chrono::seconds(20));
  ASSERT_TRUE(a.status);
  EXPECT_EQ(*a.status, kInvalid);
  EXPECT_NE(a.message.find("no transform base_link <- camera_depth_optical_frame"), std::string::npos) << a.message;
  EXPECT_FALSE(a.has_poses) << "no PoseArray for an image that was not served";

  // An encoding that is not depth, a camera_info of another size, an image without camera_info.
  client::Ros2Camera::Shot rgb{req.depth, req.camera, {101, 0}, "rgb8"};
  camera.publish(rgb);
  a = camera.await(rgb, std::chrono::seconds(20));
  ASSERT_TRUE(a.status);
  EXPECT_EQ(*a.status, kInvalid);
  EXPECT_NE(a.message.find("'rgb8'"), std::string::npos) << a.message;

  camera.broadcast(req.camera.T_base_camera, /*is_static=*/true);
  client::Ros2Camera::Shot small_info{req.depth, req.camera, {102, 0}, "", 320, 240};
  a = shoot(camera, small_info, std::chrono::seconds(20));
  ASSERT_TRUE(a.status);
  EXPECT_EQ(*a.status, kInvalid);
  EXPECT_NE(a.message.find("camera_info is 320x240"), std::string::npos) << a.message;

  client::Ros2Camera::Shot no_info{req.depth, req.camera, {103, 0}};
  no_info.with_info = false;
  camera.publish(no_info);
  a = camera.await(no_info, std::chrono::seconds(20));
  ASSERT_TRUE(a.status);
  EXPECT_EQ(*a.status, kInvalid);
  EXPECT_NE(a.message.find("no camera_info within"), std::string::npos) << a.message;

  auto s = status_when(
      client(),
      [](const formats::StatusInfo& st) {
        const auto& r = *st.ros2;
        return r.no_transform >= 1 && r.unsupported_encoding >= 1 && r.size_mismatch >= 1 && r.no_camera_info >= 1;
      },
      std::chrono::seconds(10));
  ASSERT_TRUE(s) << "the status does not count the four rejections";
  EXPECT_GE(s->results_error, 4u) << "rejected images count as requests answered with an error";
  EXPECT_TRUE(s->ready);

  // The service keeps serving: a 32FC1 image with its camera pose on rt/tf.
  cv::Mat1f metres;
  req.depth.convertTo(metres, CV_32F, 0.001);
  metres.setTo(std::numeric_limits<float>::quiet_NaN(), req.depth == 0);
  client::Ros2Camera::Shot good{metres, req.camera, {104, 0}};
  camera.broadcast(req.camera.T_base_camera, /*is_static=*/false, good.stamp);
  a = shoot(camera, good, std::chrono::seconds(30));
  ASSERT_TRUE(a.status);
  EXPECT_EQ(*a.status, graspd_msgs_msg_dds__GraspArray_Constants_STATUS_OK) << a.message;
  EXPECT_TRUE(a.has_poses);
  EXPECT_FALSE(a.poses.empty());

  // And native clients are served as before.
  auto native = client().request(req, std::chrono::seconds(30));
  ASSERT_TRUE(native) << native.error();
  EXPECT_TRUE(native->ok) << native->message;
}

// Arm planning on, with budgets for a loaded test machine.
const char* const kArmPlanning =
    "planner:\n  arm:\n    enabled: true\n    time_budget_s: 5\n    grasp_time_budget_s: 2\n";

/// The test box on a table 0.65 m in front of the robot, seen from its head.
formats::DepthRequest box_before_the_robot() {
  formats::DepthRequest request = testing::make_request(testing::named_scene("box"), {0.6, 0.87, M_PI});
  request.camera.T_base_camera =
      Eigen::Isometry3d(Eigen::Translation3d(0.65, 0.0, 0.72)) * request.camera.T_base_camera;
  return request;
}

// A ROS 2 robot's sensor_msgs/JointState on rt/joint_states (as joint_state_broadcaster
// publishes it, reliable) is what the arm is planned from.
TEST_F(Ros2FrontEnd, TheArmIsPlannedFromRtJointStates) {
  start(160, {"--config", ros2_config(kArmPlanning)});
  dds::Participant robot(160, Config{}.dds_xml());
  dds::Topic<sensor_msgs_msg_dds__JointState_> topic(robot, "rt/joint_states");
  dds::Writer<sensor_msgs_msg_dds__JointState_> writer(robot, topic, dds::Qos::RosDefault);
  const std::vector<std::string> names{"torso_lift_joint", "arm_1_joint", "arm_2_joint", "arm_3_joint",
                                       "arm_4_joint",      "arm_5_joint", "arm_6_joint", "arm_7_joint"};
  const std::vector<double> positions{0.25, 0.20, -1.34, -0.20, 1.94, -1.57, 1.37, 0.1};
  std::vector<char*> name_pointers;
  for (const auto& n : names) name_pointers.push_back(wire::lend(n));
  const std::string frame;
  sensor_msgs_msg_dds__JointState_ j{};
  j.header.frame_id = wire::lend(frame);
  wire::lend(j.name, name_pointers);
  wire::lend(j.position, positions);
  const formats::DepthRequest request = box_before_the_robot();
  ASSERT_TRUE(eventually([&] {
    writer.write(j);  // again until graspd's reader has matched and the state arrived
    auto r = client().request(request, std::chrono::seconds(30));
    return r && r->ok && r->arm && r->arm->start == positions;
  })) << "the arm was not planned from rt/joint_states";
}

// A ROS 2 image's arm plans go to rt/graspd/arm_plans as graspd_msgs/ArmPlanArray: per grasp of
// its GraspArray whether the arm reaches it and the trajectory_msgs/JointTrajectory to follow.
TEST_F(Ros2FrontEnd, ARos2ImageGetsItsArmPlansAsJointTrajectories) {
  start(163, {"--config", ros2_config(kArmPlanning)});
  dds::Participant robot(163, Config{}.dds_xml());
  dds::Topic<graspd_msgs_msg_dds__ArmPlanArray_> topic(robot, "rt/graspd/arm_plans");
  dds::Reader<graspd_msgs_msg_dds__ArmPlanArray_> plans(robot, topic, dds::Qos::RosDefault);
  const formats::DepthRequest request = box_before_the_robot();
  client::Ros2Camera camera(163);
  ASSERT_TRUE(camera.wait_connected(std::chrono::seconds(20))) << "graspd did not match the ROS 2 topics";
  camera.broadcast(request.camera.T_base_camera, /*is_static=*/true);
  client::Ros2Camera::Shot shot{request.depth, request.camera, {1700000100, 500000000}};
  const auto answer = shoot(camera, shot, std::chrono::seconds(30));
  ASSERT_TRUE(answer.ok()) << answer.message;
  // Written before the GraspArray, but on another topic: wait for it a moment.
  bool found = false;
  size_t planned = 0, with_trajectory = 0;
  ASSERT_TRUE(eventually([&] {
    plans.take_each([&](const graspd_msgs_msg_dds__ArmPlanArray_& a) {
      if (a.header.stamp.sec != shot.stamp.sec || a.header.stamp.nanosec != shot.stamp.nanosec) return;
      found = true;
      EXPECT_EQ(std::string(a.header.frame_id), kBase);
      EXPECT_EQ(a.joint_names._length, 8u);
      for (uint32_t i = 0; i < a.plans._length; ++i) {
        const auto& p = a.plans._buffer[i];
        EXPECT_LT(p.grasp_index, answer.poses.size());
        if (p.status != graspd_msgs_msg_dds__ArmPlan_Constants_STATUS_PLANNED) continue;
        ++planned;
        const auto& approach = p.approach;
        EXPECT_EQ(approach.joint_names._length, 8u);
        if (approach.points._length < 2) continue;
        const auto& last = approach.points._buffer[approach.points._length - 1];
        EXPECT_EQ(last.positions._length, 8u);
        EXPECT_GT(last.time_from_start.sec + 1e-9 * last.time_from_start.nanosec, 0.0);
        ++with_trajectory;
      }
    });
    return found;
  })) << "no ArmPlanArray for the image on rt/graspd/arm_plans";
  EXPECT_GT(planned, 0u);
  EXPECT_EQ(with_trajectory, planned);
}

TEST_F(Ros2FrontEnd, IsOffByDefault) {
  start(123);
  client::Ros2Camera camera(123);
  EXPECT_FALSE(camera.wait_connected(std::chrono::seconds(3))) << "graspd opened rt/ topics without ros2.enabled";
  auto s = client().status(std::chrono::seconds(5));
  ASSERT_TRUE(s) << s.error();
  EXPECT_FALSE(s->ros2) << "a Ros2Status without the front end";
}

TEST_F(Ros2FrontEnd, NativeRequestIdsWithTheReservedBitAreRefused) {
  start(121, {"--config", ros2_config()});
  const auto req = testing::make_request(testing::named_scene("box"), {});
  const uint64_t id = client().send(req, (uint64_t{1} << 63) | client().reserve_request_id());
  std::optional<formats::Result> answer;
  const auto deadline = Clock::now() + std::chrono::seconds(20);
  client().watch(
      [&](const formats::Result& r) {
        if (r.request_id == id) answer = r;
        return !answer;
      },
      [&] { return Clock::now() > deadline; });
  ASSERT_TRUE(answer) << "no answer to a request with a reserved id";
  EXPECT_FALSE(answer->ok);
  EXPECT_NE(answer->message.find("reserved"), std::string::npos) << answer->message;
}

}  // namespace
}  // namespace graspd::integration
