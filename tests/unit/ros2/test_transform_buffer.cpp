#include <gtest/gtest.h>

#include "graspd/ros2/transform_buffer.hpp"

namespace graspd::ros2 {
namespace {

Eigen::Isometry3d pose(double x, double y, double z, double yaw = 0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, z);
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

TEST(TransformBuffer, ChainsStaticLinksThroughTheTree) {
  TransformBuffer tf;
  tf.add("base_link", "torso", 0, pose(0, 0, 1.0), true);
  tf.add("torso", "head", 0, pose(0.1, 0, 0.3, M_PI / 2), true);
  tf.add("head", "camera", 0, pose(0.05, 0, 0), true);
  tf.add("base_link", "arm", 0, pose(0.2, 0.1, 0.8), true);

  auto T = tf.lookup("base_link", "camera", 5.0, 0.1);
  ASSERT_TRUE(T) << T.error();
  // head is turned 90 degrees: its x is the base's y.
  EXPECT_TRUE(T->translation().isApprox(Eigen::Vector3d(0.1, 0.05, 1.3), 1e-12));
  // Across branches: the camera seen from the arm.
  auto T_arm_camera = tf.lookup("arm", "camera", 5.0, 0.1);
  ASSERT_TRUE(T_arm_camera) << T_arm_camera.error();
  EXPECT_TRUE(T_arm_camera->translation().isApprox(Eigen::Vector3d(-0.1, -0.05, 0.5), 1e-12));
  // Inverse direction.
  auto T_camera_base = tf.lookup("camera", "base_link", 5.0, 0.1);
  ASSERT_TRUE(T_camera_base);
  EXPECT_TRUE((*T_camera_base * *T).matrix().isIdentity(1e-12));
}

TEST(TransformBuffer, InterpolatesDynamicLinksAndHonoursTheTolerance) {
  TransformBuffer tf;
  tf.add("odom", "base_link", 10.0, pose(0, 0, 0), false);
  tf.add("odom", "base_link", 11.0, pose(1.0, 0, 0, M_PI / 2), false);

  auto mid = tf.lookup("odom", "base_link", 10.5, 0.0);
  ASSERT_TRUE(mid) << mid.error();
  EXPECT_NEAR(mid->translation().x(), 0.5, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(mid->rotation()).angle(), M_PI / 4, 1e-9);

  EXPECT_TRUE(tf.lookup("odom", "base_link", 11.05, 0.1)) << "within the tolerance of the newest sample";
  auto late = tf.lookup("odom", "base_link", 11.5, 0.1);
  ASSERT_FALSE(late);
  EXPECT_NE(late.error().find("odom -> base_link"), std::string::npos) << late.error();
  EXPECT_TRUE(tf.lookup("odom", "base_link", 0, 0.0)) << "stamp 0 = latest, as in tf2";
}

TEST(TransformBuffer, ALinkAboveTheCommonAncestorDoesNotMatter) {
  TransformBuffer tf;
  tf.add("map", "odom", 1.0, pose(3, 0, 0), false);  // stale
  tf.add("odom", "base_link", 100.0, pose(0, 0, 0), false);
  tf.add("base_link", "camera", 0, pose(0, 0, 1), true);
  auto T = tf.lookup("base_link", "camera", 100.0, 0.1);
  ASSERT_TRUE(T) << T.error();
  EXPECT_NEAR(T->translation().z(), 1.0, 1e-12);
  EXPECT_FALSE(tf.lookup("map", "camera", 100.0, 0.1)) << "but it does where the chain needs it";
}

TEST(TransformBuffer, SaysWhyFramesAreNotConnected) {
  TransformBuffer empty;
  auto none = empty.lookup("base_link", "camera", 1.0, 0.1);
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().find("no transform received"), std::string::npos) << none.error();

  TransformBuffer tf;
  tf.add("base_link", "arm", 0, pose(0, 0, 1), true);
  tf.add("camera_link", "camera", 0, pose(0, 0, 1), true);
  auto apart = tf.lookup("base_link", "camera", 1.0, 0.1);
  ASSERT_FALSE(apart);
  EXPECT_NE(apart.error().find("camera -> camera_link"), std::string::npos) << apart.error();
  EXPECT_EQ(tf.frame_count(), 4u);
}

TEST(TransformBuffer, ForgetsDynamicSamplesBeyondTheCache) {
  TransformBuffer tf(2.0);
  for (int i = 0; i <= 10; ++i) tf.add("odom", "base_link", i, pose(i, 0, 0), false);
  EXPECT_FALSE(tf.lookup("odom", "base_link", 5.0, 0.1));
  auto recent = tf.lookup("odom", "base_link", 9.5, 0.0);
  ASSERT_TRUE(recent);
  EXPECT_NEAR(recent->translation().x(), 9.5, 1e-12);
}

TEST(TransformBuffer, ReadsTfMessagesAndSkipsBrokenTransforms) {
  geometry_msgs_msg_dds__TransformStamped_ ts[3]{};
  std::string base = "base_link", camera = "camera", empty;
  ts[0].header.frame_id = wire::lend(base);
  ts[0].child_frame_id = wire::lend(camera);
  ts[0].transform.translation = {0.1, 0.2, 0.3};
  ts[0].transform.rotation = {0, 0, std::sin(M_PI / 4), std::cos(M_PI / 4)};
  ts[1].header.frame_id = wire::lend(base);
  ts[1].child_frame_id = wire::lend(empty);  // no child frame
  ts[1].transform.rotation = {0, 0, 0, 1};
  ts[2].header.frame_id = wire::lend(base);
  ts[2].child_frame_id = wire::lend(base);  // zero quaternion, and its own parent
  tf2_msgs_msg_dds__TFMessage_ message{};
  wire::lend(message.transforms, ts, 3);

  TransformBuffer tf;
  EXPECT_EQ(tf.add(message, true), 1u);
  auto T = tf.lookup("base_link", "camera", 7.0, 0.0);
  ASSERT_TRUE(T) << T.error();
  EXPECT_TRUE(T->translation().isApprox(Eigen::Vector3d(0.1, 0.2, 0.3)));
  EXPECT_TRUE((T->rotation() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
}

}  // namespace
}  // namespace graspd::ros2
