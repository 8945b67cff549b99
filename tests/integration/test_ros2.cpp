// graspd's ROS 2 front end as a ROS 2 camera driver sees it: sensor_msgs Image + CameraInfo and
// TF on rt/ topics in, geometry_msgs PoseArray and graspd_msgs GraspArray out. The "camera" here
// writes the ROS 2 wire types of idl/ros2.idl with a real Cyclone participant, the way
// rmw_cyclonedds would.
#include <fstream>
#include <limits>
#include <thread>

#include <gtest/gtest.h>

#include "daemon_fixture.hpp"
#include "graspd/common/config.hpp"
#include "graspd/common/dds.hpp"
#include "graspd/common/topics.hpp"
#include "graspd/testing/scenes.hpp"

namespace graspd::integration {
namespace {

using Clock = std::chrono::steady_clock;

constexpr const char* kBase = "base_link";
constexpr const char* kCameraFrame = "camera_depth_optical_frame";

/// A ROS 2 depth camera with its TF broadcaster, on the rt/ topics graspd reads by default.
class RosCamera {
 public:
  explicit RosCamera(uint32_t domain)
      : participant_(domain, Config{}.dds_xml()),
        image_t_(participant_, "rt/camera/depth/image_rect_raw"),
        info_t_(participant_, "rt/camera/depth/camera_info"),
        tf_t_(participant_, topics::kRosTf),
        tf_static_t_(participant_, topics::kRosTfStatic),
        poses_t_(participant_, "rt/graspd/grasp_poses"),
        grasps_t_(participant_, "rt/graspd/grasps"),
        images_(participant_, image_t_, dds::Qos::SensorData),
        infos_(participant_, info_t_, dds::Qos::SensorData),
        tf_(participant_, tf_t_, dds::Qos::RosDefault),
        tf_static_(participant_, tf_static_t_, dds::Qos::Latest),
        poses_(participant_, poses_t_, dds::Qos::RosDefault),
        grasps_(participant_, grasps_t_, dds::Qos::RosDefault),
        waitset_(participant_) {
    waitset_.attach(poses_);
    waitset_.attach(grasps_);
  }

  /// Waits until graspd reads the camera and the camera reads graspd's answers.
  bool connected(std::chrono::seconds timeout) {
    const auto deadline = Clock::now() + timeout;
    while (Clock::now() < deadline) {
      if (images_.matched() && infos_.matched() && poses_.matched() && grasps_.matched()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }

  void broadcast(const Eigen::Isometry3d& T_base_camera, bool is_static, graspd_v1_Time stamp = {}) {
    geometry_msgs_msg_dds__TransformStamped_ ts{};
    std::string base = kBase, camera = kCameraFrame;
    ts.header.stamp = {stamp.sec, stamp.nanosec};
    ts.header.frame_id = wire::lend(base);
    ts.child_frame_id = wire::lend(camera);
    const Eigen::Quaterniond q(T_base_camera.rotation());
    ts.transform.translation = {T_base_camera.translation().x(), T_base_camera.translation().y(),
                                T_base_camera.translation().z()};
    ts.transform.rotation = {q.x(), q.y(), q.z(), q.w()};
    tf2_msgs_msg_dds__TFMessage_ m{};
    wire::lend(m.transforms, &ts, 1);
    (is_static ? tf_static_ : tf_).write(m);
  }

  /// Publishes the depth image of a request and its camera_info. Everything is overridable to
  /// make the broken inputs a driver can send.
  struct Shot {
    cv::Mat depth;  // CV_16UC1 mm or CV_32FC1 m
    client::CameraInfo camera;
    graspd_v1_Time stamp;
    std::string encoding = "";   // empty: from the depth type
    int info_width = -1, info_height = -1;
    bool with_info = true;
  };
  void publish(const Shot& s) {
    std::string frame = kCameraFrame;
    const std::string encoding =
        !s.encoding.empty() ? s.encoding : (s.depth.type() == CV_16UC1 ? "16UC1" : "32FC1");
    sensor_msgs_msg_dds__Image_ image{};
    image.header = {{s.stamp.sec, s.stamp.nanosec}, wire::lend(frame)};
    image.height = static_cast<uint32_t>(s.depth.rows);
    image.width = static_cast<uint32_t>(s.depth.cols);
    image.encoding = const_cast<char*>(encoding.c_str());
    image.step = static_cast<uint32_t>(s.depth.step[0]);
    wire::lend(image.data, s.depth.data, s.depth.total() * s.depth.elemSize());
    sensor_msgs_msg_dds__CameraInfo_ info{};
    std::string model = "plumb_bob";
    std::vector<double> d(5, 0.0);
    info.header = image.header;
    info.width = s.info_width >= 0 ? static_cast<uint32_t>(s.info_width) : image.width;
    info.height = s.info_height >= 0 ? static_cast<uint32_t>(s.info_height) : image.height;
    info.distortion_model = wire::lend(model);
    wire::lend(info.d, d);
    std::copy(s.camera.k.begin(), s.camera.k.end(), info.k);
    info.r[0] = info.r[4] = info.r[8] = 1;
    if (s.with_info) infos_.write(info);
    images_.write(image);
  }

  struct Answer {
    std::optional<geometry_msgs_msg_dds__PoseArray_> poses;  // scalars only; poses copied below
    std::vector<Eigen::Isometry3d> pose_list;
    std::string poses_frame;
    std::optional<uint8_t> status;
    std::string message;
    size_t grasps = 0;
  };
  /// The answer to the image of `stamp`: the GraspArray, and the PoseArray when it is ok. Sensor
  /// data is best effort, so the shot is sent again if nothing came back for a while.
  Answer await(const Shot& shot, std::chrono::seconds timeout) {
    Answer a;
    const auto deadline = Clock::now() + timeout;
    auto resend = Clock::now() + std::chrono::seconds(2);
    auto same = [&](const auto& header) {
      return header.stamp.sec == shot.stamp.sec && header.stamp.nanosec == shot.stamp.nanosec;
    };
    while (Clock::now() < deadline) {
      waitset_.wait(std::chrono::milliseconds(50));
      grasps_.take_each([&](const graspd_msgs_msg_dds__GraspArray_& g) {
        if (!same(g.header) || a.status) return;
        a.status = g.status;
        a.message = wire::to_string(g.message);
        a.grasps = g.grasps._length;
      });
      poses_.take_each([&](const geometry_msgs_msg_dds__PoseArray_& p) {
        if (!same(p.header) || !a.pose_list.empty()) return;
        a.poses_frame = wire::to_string(p.header.frame_id);
        for (uint32_t i = 0; i < p.poses._length; ++i) {
          const auto& q = p.poses._buffer[i];
          Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
          T.linear() = Eigen::Quaterniond(q.orientation.w, q.orientation.x, q.orientation.y, q.orientation.z)
                           .toRotationMatrix();
          T.translation() = Eigen::Vector3d(q.position.x, q.position.y, q.position.z);
          a.pose_list.push_back(T);
        }
        a.poses.emplace();
      });
      const bool ok = a.status && *a.status == graspd_msgs_msg_dds__GraspArray_Constants_STATUS_OK;
      if (a.status && (!ok || a.poses)) return a;
      if (!a.status && Clock::now() > resend) {
        publish(shot);
        resend = Clock::now() + std::chrono::seconds(2);
      }
    }
    return a;
  }

 private:
  dds::Participant participant_;
  dds::Topic<sensor_msgs_msg_dds__Image_> image_t_;
  dds::Topic<sensor_msgs_msg_dds__CameraInfo_> info_t_;
  dds::Topic<tf2_msgs_msg_dds__TFMessage_> tf_t_, tf_static_t_;
  dds::Topic<geometry_msgs_msg_dds__PoseArray_> poses_t_;
  dds::Topic<graspd_msgs_msg_dds__GraspArray_> grasps_t_;
  dds::Writer<sensor_msgs_msg_dds__Image_> images_;
  dds::Writer<sensor_msgs_msg_dds__CameraInfo_> infos_;
  dds::Writer<tf2_msgs_msg_dds__TFMessage_> tf_, tf_static_;
  dds::Reader<geometry_msgs_msg_dds__PoseArray_> poses_;
  dds::Reader<graspd_msgs_msg_dds__GraspArray_> grasps_;
  dds::WaitSet waitset_;
};

std::string ros2_config(const std::string& extra = "") {
  const std::string path = ::testing::TempDir() + "/graspd-ros2-" + std::to_string(getpid()) + ".yaml";
  std::ofstream(path) << "ros2:\n  enabled: true\n  base_frame: " << kBase << "\n  wait_s: 0.3\n" << extra;
  return path;
}

/// Polls the status until pred holds (the daemon publishes it every status period).
template <class Pred>
std::optional<client::StatusInfo> status_when(client::Client& c, Pred pred, std::chrono::seconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    auto s = c.status(std::chrono::seconds(2), true);
    if (s && s->ros2 && pred(*s)) return *s;
  }
  return std::nullopt;
}

class Ros2FrontEnd : public DaemonTest {};

TEST_F(Ros2FrontEnd, ARos2CameraGetsTheGraspsTheNativeTopicGives) {
  start(117, {"--config", ros2_config()});
  const auto req = testing::make_request(testing::named_scene("box"), {});
  auto native = client().request(req, std::chrono::seconds(30));
  ASSERT_TRUE(native) << native.error();
  ASSERT_TRUE(native->ok) << native->message;
  ASSERT_FALSE(native->grasps.empty());

  RosCamera camera(117);
  ASSERT_TRUE(camera.connected(std::chrono::seconds(20))) << "graspd did not match the ROS 2 topics";
  camera.broadcast(req.camera.T_base_camera, /*is_static=*/true);
  const RosCamera::Shot shot{req.depth, req.camera, {1700000000, 250000000}};
  camera.publish(shot);
  const auto answer = camera.await(shot, std::chrono::seconds(30));
  ASSERT_TRUE(answer.status) << "no GraspArray for the image";
  ASSERT_EQ(*answer.status, graspd_msgs_msg_dds__GraspArray_Constants_STATUS_OK) << answer.message;
  EXPECT_EQ(answer.poses_frame, kBase);
  ASSERT_EQ(answer.pose_list.size(), native->grasps.size());
  EXPECT_EQ(answer.grasps, native->grasps.size());
  for (size_t i = 0; i < answer.pose_list.size(); ++i) {
    EXPECT_TRUE(answer.pose_list[i].matrix().isApprox(native->grasps[i].T_base_grasp.matrix(), 1e-6))
        << "grasp " << i << "\nROS 2:\n" << answer.pose_list[i].matrix() << "\nnative:\n"
        << native->grasps[i].T_base_grasp.matrix();
  }

  auto s = status_when(client(), [](const client::StatusInfo& st) { return st.ros2->images_served >= 1; },
                       std::chrono::seconds(10));
  ASSERT_TRUE(s);
  EXPECT_EQ(s->ros2->image_topic, "rt/camera/depth/image_rect_raw");
  EXPECT_EQ(s->ros2->transform_source, "tf");
  EXPECT_GE(s->ros2->transforms_received, 1u);
  EXPECT_EQ(s->ros2->no_transform, 0u);

  // A burst faster than graspd serves: the newest image is served, the ones it replaced while
  // the pipeline was full are counted, and every image read is accounted for.
  RosCamera::Shot burst = shot;
  for (uint32_t i = 1; i <= 6; ++i) {
    burst.stamp = {1700000001, i};
    camera.publish(burst);
  }
  const auto last = camera.await(burst, std::chrono::seconds(30));
  ASSERT_TRUE(last.status) << "the newest image of the burst was not answered";
  EXPECT_EQ(*last.status, graspd_msgs_msg_dds__GraspArray_Constants_STATUS_OK) << last.message;
  s = status_when(
      client(),
      [](const client::StatusInfo& st) {
        const auto& r = *st.ros2;
        return r.images_received == r.images_served + r.skipped_busy + r.no_camera_info + r.no_transform +
                                        r.unsupported_encoding + r.size_mismatch + r.invalid_camera_info &&
               r.results_published == r.images_served + r.no_camera_info + r.no_transform +
                                          r.unsupported_encoding + r.size_mismatch + r.invalid_camera_info;
      },
      std::chrono::seconds(10));
  ASSERT_TRUE(s) << "images read by graspd are not all accounted for";
  EXPECT_GE(s->ros2->skipped_busy, 1u);
  EXPECT_GE(s->ros2->images_received, 5u);
}

TEST_F(Ros2FrontEnd, BadInputIsCountedAnsweredAndTheNextGoodImageIsServed) {
  start(118, {"--config", ros2_config()});
  const auto req = testing::make_request(testing::named_scene("box"), {});
  RosCamera camera(118);
  ASSERT_TRUE(camera.connected(std::chrono::seconds(20)));
  const uint8_t kInvalid = graspd_msgs_msg_dds__GraspArray_Constants_STATUS_INVALID_INPUT;

  // No transform yet: answered after ros2.wait_s.
  const RosCamera::Shot no_tf{req.depth, req.camera, {100, 0}};
  camera.publish(no_tf);
  auto a = camera.await(no_tf, std::chrono::seconds(20));
  ASSERT_TRUE(a.status);
  EXPECT_EQ(*a.status, kInvalid);
  EXPECT_NE(a.message.find("no transform base_link <- camera_depth_optical_frame"), std::string::npos) << a.message;
  EXPECT_FALSE(a.poses) << "no PoseArray for an image that was not served";

  // An encoding that is not depth, a camera_info of another size, an image without camera_info.
  RosCamera::Shot rgb{req.depth, req.camera, {101, 0}, "rgb8"};
  camera.publish(rgb);
  a = camera.await(rgb, std::chrono::seconds(20));
  ASSERT_TRUE(a.status);
  EXPECT_EQ(*a.status, kInvalid);
  EXPECT_NE(a.message.find("'rgb8'"), std::string::npos) << a.message;

  camera.broadcast(req.camera.T_base_camera, /*is_static=*/true);
  RosCamera::Shot small_info{req.depth, req.camera, {102, 0}, "", 320, 240};
  camera.publish(small_info);
  a = camera.await(small_info, std::chrono::seconds(20));
  ASSERT_TRUE(a.status);
  EXPECT_EQ(*a.status, kInvalid);
  EXPECT_NE(a.message.find("camera_info is 320x240"), std::string::npos) << a.message;

  RosCamera::Shot no_info{req.depth, req.camera, {103, 0}};
  no_info.with_info = false;
  camera.publish(no_info);
  a = camera.await(no_info, std::chrono::seconds(20));
  ASSERT_TRUE(a.status);
  EXPECT_EQ(*a.status, kInvalid);
  EXPECT_NE(a.message.find("no camera_info within"), std::string::npos) << a.message;

  auto s = status_when(
      client(),
      [](const client::StatusInfo& st) {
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
  const RosCamera::Shot good{metres, req.camera, {104, 0}};
  camera.broadcast(req.camera.T_base_camera, /*is_static=*/false, good.stamp);
  camera.publish(good);
  a = camera.await(good, std::chrono::seconds(30));
  ASSERT_TRUE(a.status);
  EXPECT_EQ(*a.status, graspd_msgs_msg_dds__GraspArray_Constants_STATUS_OK) << a.message;
  EXPECT_TRUE(a.poses);
  EXPECT_FALSE(a.pose_list.empty());

  // And native clients are served as before.
  auto native = client().request(req, std::chrono::seconds(30));
  ASSERT_TRUE(native) << native.error();
  EXPECT_TRUE(native->ok) << native->message;
}

TEST_F(Ros2FrontEnd, NativeRequestIdsWithTheReservedBitAreRefused) {
  start(121, {"--config", ros2_config()});
  const auto req = testing::make_request(testing::named_scene("box"), {});
  const uint64_t id = client().send(req, (uint64_t{1} << 63) | client().reserve_request_id());
  std::optional<client::Result> answer;
  const auto deadline = Clock::now() + std::chrono::seconds(20);
  client().watch(
      [&](const client::Result& r) {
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
