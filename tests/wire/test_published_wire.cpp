// The wire as it was published. A client built from graspd's v1 IDL and a ROS 2 node built from
// its ROS 2 message types, both as they were published (v1_published.idl, ros2_published.idl:
// frozen copies), must be served by today's graspd on every public topic; and today's IDL files
// must still declare every published type with the same members, literals and annotations.
//
// This executable links none of graspd's libraries: like a third-party client, it has only its
// own generated types, Cyclone's C API and graspd's executables, which it runs as child processes.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <dds/dds.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "ros2_published.h"
#include "v1_published.h"
#include "wire_client.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

const std::vector<std::string> kArmJoints{"torso_lift_joint", "arm_1_joint", "arm_2_joint", "arm_3_joint",
                                          "arm_4_joint",      "arm_5_joint", "arm_6_joint", "arm_7_joint"};
const std::vector<double> kArmPosture{0.25, 0.20, -1.34, -0.20, 1.94, -1.57, 1.37, 0.1};

using namespace wire_client;

// ---- the scene: graspd-testscene's box on a table before the robot ----

struct Scene {
  cv::Mat depth;  // 16UC1, millimetres
  double k[9];
  std::vector<double> d;
  double T_base_camera[16];
};

Scene box_before_the_robot(const fs::path& dir) {
  Scene s;
  const std::string cmd = std::string(GRASPD_BIN_DIR) +
                          "/graspd-testscene --scene box --distance 0.6 --phi 49.85 "
                          "--theta 180 --out " +
                          dir.string() + " > /dev/null";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  s.depth = cv::imread((dir / "depth.png").string(), cv::IMREAD_UNCHANGED);
  const auto camera = nlohmann::json::parse(read_file(dir / "camera.json"));
  for (int i = 0; i < 9; ++i) s.k[i] = camera.at("K").at(i);
  for (const auto& v : camera.value("D", nlohmann::json::array())) s.d.push_back(v);
  // The table's edge 0.6 m before the robot's base, its top 0.72 m above its floor.
  const double offset[3] = {0.65, 0.0, 0.72};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      s.T_base_camera[4 * r + c] =
          camera.at("T_base_camera").at(r).at(c).get<double>() + (c == 3 && r < 3 ? offset[r] : 0);
  return s;
}

// ---- graspd, started once for every test here ----

class PublishedWire : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::path(::testing::TempDir()) / ("graspd-wire-" + std::to_string(getpid()));
    fs::create_directories(dir_);
    const std::string xml = read_file(fs::path(GRASPD_SOURCE_DIR) / "deploy" / "cyclonedds.xml");
    domain_ = dds_create_domain(kDomain, xml.c_str());
    ASSERT_GT(domain_, 0) << dds_strretcode(domain_);
    std::ofstream(dir_ / "graspd.yaml") << "planner:\n  arm:\n    enabled: true\n    time_budget_s: 5\n"
                                           "    grasp_time_budget_s: 2\n"
                                           "ros2:\n  enabled: true\n  base_frame: base_link\n  wait_s: 0.3\n";
    daemon_ = std::make_unique<Process>(
        std::string(GRASPD_BIN_DIR) + "/graspd",
        std::vector<std::string>{"--domain", std::to_string(kDomain), "--config", (dir_ / "graspd.yaml").string()},
        dir_ / "graspd.log");
    scene_ = box_before_the_robot(dir_ / "scene");
  }
  static void TearDownTestSuite() {
    daemon_.reset();
    if (domain_ > 0) dds_delete(domain_);
  }

  static std::string daemon_log() { return read_file(dir_ / "graspd.log"); }

  /// A v1 DepthFrame of the scene (its memory borrowed from `scene_` and `encoding`).
  static graspd_v1_DepthFrame frame(uint64_t id, const char* stream, const char* encoding = "16UC1") {
    graspd_v1_DepthFrame f{};
    f.header.stamp = {1700000000, static_cast<uint32_t>(id % 1000000000)};
    f.header.frame_id = const_cast<char*>("camera");
    f.request_id = id;
    f.stream_id = const_cast<char*>(stream);
    f.camera.width = static_cast<uint32_t>(scene_.depth.cols);
    f.camera.height = static_cast<uint32_t>(scene_.depth.rows);
    std::memcpy(f.camera.k, scene_.k, sizeof f.camera.k);
    f.camera.distortion_model = const_cast<char*>(scene_.d.empty() ? "" : "plumb_bob");
    lend(f.camera.d, scene_.d.data(), scene_.d.size());
    std::memcpy(f.T_base_camera, scene_.T_base_camera, sizeof f.T_base_camera);
    f.height = f.camera.height;
    f.width = f.camera.width;
    f.encoding = const_cast<char*>(encoding);
    f.step = f.width * 2;
    lend(f.data, scene_.depth.data, scene_.depth.total() * 2);
    f.target.kind = graspd_v1_TARGET_NONE;
    return f;
  }

  static inline fs::path dir_;
  static inline dds_entity_t domain_ = 0;
  static inline std::unique_ptr<Process> daemon_;
  static inline Scene scene_;
};

/// A client built from the published v1 IDL: every endpoint on a public topic, with the QoS the
/// IDL documents.
struct V1Client {
  Peer peer;
  dds_entity_t frames = peer.writer(&graspd_v1_DepthFrame_desc, "graspd/v1/depth_frame", Qos::Reliable);
  dds_entity_t joints = peer.writer(&graspd_v1_JointState_desc, "graspd/v1/joint_state", Qos::Reliable);
  dds_entity_t results = peer.reader(&graspd_v1_GraspResult_desc, "graspd/v1/grasp_result", Qos::Reliable);
  dds_entity_t arm = peer.reader(&graspd_v1_ArmPlanResult_desc, "graspd/v1/arm_plans", Qos::Reliable);
  dds_entity_t status = peer.reader(&graspd_v1_ServiceStatus_desc, "graspd/v1/service_status", Qos::Latest);
  dds_entity_t ros2 = peer.reader(&graspd_v1_Ros2Status_desc, "graspd/v1/ros2_status", Qos::Latest);
  dds_entity_t delivery = peer.reader(&graspd_v1_DeliveryStatus_desc, "graspd/v1/delivery_status", Qos::Latest);
  dds_entity_t places = peer.reader(&graspd_v1_WorkerPlaces_desc, "graspd/v1/workers", Qos::Latest);

  std::vector<std::pair<const char*, std::pair<dds_entity_t, bool>>> endpoints() const {
    return {{"depth_frame", {frames, true}},        {"joint_state", {joints, true}},
            {"grasp_result", {results, false}},     {"arm_plans", {arm, false}},
            {"service_status", {status, false}},    {"ros2_status", {ros2, false}},
            {"delivery_status", {delivery, false}}, {"workers", {places, false}}};
  }

  bool ready() {
    bool ready = false;
    take_each<graspd_v1_ServiceStatus>(status, [&](const graspd_v1_ServiceStatus& s) { ready = s.ready; });
    return ready;
  }
};

// Today's graspd.idl declares every v1 type as it was published: the same names, members,
// literals and annotations (comments may differ). Header and Target live on as FrameHeader and
// TargetRegion, the same declarations under their new names.
TEST_F(PublishedWire, TodaysV1TypesAreTheOnesPublished) {
  const auto published = declarations(read_file(fs::path(GRASPD_SOURCE_DIR) / "tests/wire/v1_published.idl"));
  const auto today = declarations(v1_module(read_file(fs::path(GRASPD_SOURCE_DIR) / "idl/graspd.idl")));
  ASSERT_GE(published.size(), 28u);
  const std::map<std::string, std::string> renamed{{"Header", "FrameHeader"}, {"Target", "TargetRegion"}};
  for (const auto& [name, decl] : published) {
    std::string expected = decl, now_name = name;
    if (renamed.count(name)) now_name = renamed.at(name);
    for (const auto& [old_name, new_name] : renamed) {
      expected = std::regex_replace(expected, std::regex("\\b" + old_name + "\\b"), new_name);
    }
    ASSERT_TRUE(today.count(now_name)) << name << " is no longer declared in idl/graspd.idl";
    EXPECT_EQ(today.at(now_name), expected) << name << " changed since it was published";
  }
}

// The same for the versions after v1: each module's types as they were published.
TEST_F(PublishedWire, TodaysV2AndV3TypesAreTheOnesPublished) {
  const std::string frozen = read_file(fs::path(GRASPD_SOURCE_DIR) / "tests/wire/v2_v3_published.idl");
  const std::string idl = read_file(fs::path(GRASPD_SOURCE_DIR) / "idl/graspd.idl");
  for (const char* version : {"v2", "v3"}) {
    const auto published = declarations(module_text(frozen, version));
    const auto today = declarations(module_text(idl, version));
    ASSERT_FALSE(published.empty()) << version;
    for (const auto& [name, decl] : published) {
      ASSERT_TRUE(today.count(name)) << version << "::" << name << " is no longer declared in idl/graspd.idl";
      EXPECT_EQ(today.at(name), decl) << version << "::" << name << " changed since it was published";
    }
  }
}

// Today's ros2.idl declares the published ROS 2 message types and constants unchanged.
TEST_F(PublishedWire, TodaysRos2TypesAreTheOnesPublished) {
  const auto strip = [](std::string idl) {
    idl = std::regex_replace(idl, std::regex("//[^\n]*"), "");
    return std::regex_replace(idl, std::regex(R"(\s+)"), " ");
  };
  const auto published = read_file(fs::path(GRASPD_SOURCE_DIR) / "tests/wire/ros2_published.idl");
  const auto today = read_file(fs::path(GRASPD_SOURCE_DIR) / "idl/ros2.idl");
  EXPECT_EQ(strip(today), strip(published)) << "idl/ros2.idl changed since its types were published";
  EXPECT_EQ(declarations(today).size(), declarations(published).size());
}

// A client built from the published v1 IDL matches every public topic of today's graspd, reads a
// sample on each, and is served: its joint state is what the arm is planned from, its frame gets
// grasps and arm plans, a malformed frame gets the v1 error status.
TEST_F(PublishedWire, AClientOfThePublishedV1IdlIsServedOnEveryPublicTopic) {
  V1Client c;
  ASSERT_TRUE(c.peer.ok());
  ASSERT_TRUE(eventually([&] { return c.ready(); }, 60s)) << "no ready ServiceStatus read\n" << daemon_log();
  for (const auto& [name, e] : c.endpoints()) {
    EXPECT_TRUE(eventually([&, e = e] { return matched(e.first, e.second) > 0; }, 10s)) << name << " never matched";
    EXPECT_EQ(incompatible(e.first, e.second), 0u) << name;
  }
  bool got_delivery = false, got_places = false, got_ros2 = false;
  EXPECT_TRUE(eventually([&] {
    take_each<graspd_v1_DeliveryStatus>(c.delivery, [&](const auto&) { got_delivery = true; });
    take_each<graspd_v1_WorkerPlaces>(c.places,
                                      [&](const graspd_v1_WorkerPlaces& p) { got_places = p.workers._length >= 3; });
    take_each<graspd_v1_Ros2Status>(c.ros2, [&](const graspd_v1_Ros2Status& s) {
      got_ros2 = std::string(s.image_topic) == "rt/camera/depth/image_rect_raw";
    });
    return got_delivery && got_places && got_ros2;
  })) << "delivery "
      << got_delivery << ", places " << got_places << ", ros2 " << got_ros2;

  std::vector<char*> names;
  for (const auto& n : kArmJoints) names.push_back(const_cast<char*>(n.c_str()));
  graspd_v1_JointState joints{};
  joints.header.frame_id = const_cast<char*>("");
  lend(joints.name, names.data(), names.size());
  lend(joints.position, kArmPosture.data(), kArmPosture.size());

  std::mt19937_64 rng(std::random_device{}());
  uint64_t id = (rng() & 0x7fffffff00000000ull) | 1;
  bool planned_from_ours = false;
  size_t grasps = 0;
  // The joint state again with every frame until the planner has it: its writer is matched, but
  // the daemon forwards it to the planner asynchronously.
  ASSERT_TRUE(eventually(
      [&] {
        EXPECT_EQ(dds_write(c.joints, &joints), DDS_RETCODE_OK);
        const graspd_v1_DepthFrame f = frame(++id, "");
        EXPECT_EQ(dds_write(c.frames, &f), DDS_RETCODE_OK);
        bool answered = false;
        eventually([&] {
          take_each<graspd_v1_GraspResult>(c.results, [&](const graspd_v1_GraspResult& r) {
            if (r.request_id != id) return;
            answered = true;
            EXPECT_EQ(r.status, graspd_v1_STATUS_OK) << r.message;
            grasps = r.grasps._length;
          });
          return answered;
        });
        // Its plans were written before it.
        take_each<graspd_v1_ArmPlanResult>(c.arm, [&](const graspd_v1_ArmPlanResult& a) {
          if (a.request_id != id) return;
          planned_from_ours = std::vector<double>(a.start._buffer, a.start._buffer + a.start._length) == kArmPosture;
          EXPECT_EQ(a.joint_names._length, kArmJoints.size());
        });
        return answered && planned_from_ours;
      },
      60s))
      << "no answer with arm plans from the joint state sent\n"
      << daemon_log();
  EXPECT_GT(grasps, 0u);

  const graspd_v1_DepthFrame bad = frame(++id, "", "rgb8");
  ASSERT_EQ(dds_write(c.frames, &bad), DDS_RETCODE_OK);
  bool refused = false;
  EXPECT_TRUE(eventually([&] {
    take_each<graspd_v1_GraspResult>(c.results, [&](const graspd_v1_GraspResult& r) {
      if (r.request_id != id) return;
      refused = true;
      EXPECT_EQ(r.status, graspd_v1_STATUS_INVALID_FRAME);
      EXPECT_NE(std::string(r.message).find("rgb8"), std::string::npos) << r.message;
    });
    return refused;
  }));
}

// Frames of one stream that a newer one replaced are "skipped": a v1 reader, whose enum has no
// such literal, is told STATUS_UNAVAILABLE with a message that starts "skipped:". Every frame is
// answered once, and never with a literal v1 does not know.
TEST_F(PublishedWire, AV1ClientIsToldOfSkippedFramesInV1Terms) {
  V1Client c;
  ASSERT_TRUE(eventually([&] { return c.ready(); }, 60s)) << daemon_log();
  ASSERT_TRUE(eventually([&] { return matched(c.frames, true) > 0 && matched(c.results, false) > 0; }, 10s));
  std::mt19937_64 rng(std::random_device{}());
  const uint64_t first = (rng() & 0x7fffffff00000000ull) | 1;
  constexpr int kBurst = 8;
  for (int i = 0; i < kBurst; ++i) {
    const graspd_v1_DepthFrame f = frame(first + static_cast<uint64_t>(i), "burst");
    ASSERT_EQ(dds_write(c.frames, &f), DDS_RETCODE_OK);
  }
  std::map<uint64_t, int> answers;
  int skipped = 0;
  ASSERT_TRUE(eventually(
      [&] {
        take_each<graspd_v1_GraspResult>(c.results, [&](const graspd_v1_GraspResult& r) {
          if (r.request_id < first || r.request_id >= first + kBurst) return;
          ++answers[r.request_id];
          EXPECT_LE(static_cast<int>(r.status), static_cast<int>(graspd_v1_STATUS_INTERNAL_ERROR));
          EXPECT_TRUE(r.status == graspd_v1_STATUS_OK || r.status == graspd_v1_STATUS_UNAVAILABLE) << r.message;
          if (r.status == graspd_v1_STATUS_UNAVAILABLE && std::string(r.message).rfind("skipped:", 0) == 0) ++skipped;
        });
        return answers.size() == static_cast<size_t>(kBurst);
      },
      60s))
      << answers.size() << " of " << kBurst << " answered";
  for (const auto& [id, n] : answers) EXPECT_EQ(n, 1) << "request " << id;
  EXPECT_GT(skipped, 0) << "a burst of " << kBurst << " frames of one stream skipped none";
}

// A ROS 2 node built from the published message types is served: its static transform, camera
// image and camera_info, and joint state are read; its grasps come as PoseArray and GraspArray,
// its arm plans as ArmPlanArray, planned from its joint state.
TEST_F(PublishedWire, ARos2NodeOfThePublishedMessagesIsServed) {
  Peer robot;
  const dds_entity_t image =
      robot.writer(&sensor_msgs_msg_dds__Image__desc, "rt/camera/depth/image_rect_raw", Qos::RosSensor);
  const dds_entity_t info =
      robot.writer(&sensor_msgs_msg_dds__CameraInfo__desc, "rt/camera/depth/camera_info", Qos::RosSensor);
  const dds_entity_t tf = robot.writer(&tf2_msgs_msg_dds__TFMessage__desc, "rt/tf_static", Qos::RosLatched);
  const dds_entity_t joints = robot.writer(&sensor_msgs_msg_dds__JointState__desc, "rt/joint_states", Qos::RosReliable);
  const dds_entity_t poses =
      robot.reader(&geometry_msgs_msg_dds__PoseArray__desc, "rt/graspd/grasp_poses", Qos::RosReliable);
  const dds_entity_t grasps =
      robot.reader(&graspd_msgs_msg_dds__GraspArray__desc, "rt/graspd/grasps", Qos::RosReliable);
  const dds_entity_t plans =
      robot.reader(&graspd_msgs_msg_dds__ArmPlanArray__desc, "rt/graspd/arm_plans", Qos::RosReliable);
  const std::vector<std::pair<dds_entity_t, bool>> all{{image, true},  {info, true},    {tf, true},    {joints, true},
                                                       {poses, false}, {grasps, false}, {plans, false}};
  for (const auto& [e, w] : all) {
    ASSERT_TRUE(eventually([&, e = e, w = w] { return matched(e, w) > 0; }, 60s)) << "an rt/ endpoint never matched\n"
                                                                                  << daemon_log();
    EXPECT_EQ(incompatible(e, w), 0u);
  }
  // The camera's pose, latched (base_link -> camera_depth_optical_frame).
  const double* T = scene_.T_base_camera;
  geometry_msgs_msg_dds__TransformStamped_ ts{};
  ts.header.frame_id = const_cast<char*>("base_link");
  ts.child_frame_id = const_cast<char*>("camera_depth_optical_frame");
  ts.transform.translation = {T[3], T[7], T[11]};
  {  // rotation matrix -> quaternion (the matrix is a rotation: trace > -1 is not assumed)
    const double m00 = T[0], m11 = T[5], m22 = T[10];
    double w, x, y, z;
    if (m00 + m11 + m22 > 0) {
      const double s = 2 * std::sqrt(1 + m00 + m11 + m22);
      w = s / 4, x = (T[9] - T[6]) / s, y = (T[2] - T[8]) / s, z = (T[4] - T[1]) / s;
    } else if (m00 > m11 && m00 > m22) {
      const double s = 2 * std::sqrt(1 + m00 - m11 - m22);
      w = (T[9] - T[6]) / s, x = s / 4, y = (T[1] + T[4]) / s, z = (T[2] + T[8]) / s;
    } else if (m11 > m22) {
      const double s = 2 * std::sqrt(1 + m11 - m00 - m22);
      w = (T[2] - T[8]) / s, x = (T[1] + T[4]) / s, y = s / 4, z = (T[6] + T[9]) / s;
    } else {
      const double s = 2 * std::sqrt(1 + m22 - m00 - m11);
      w = (T[4] - T[1]) / s, x = (T[2] + T[8]) / s, y = (T[6] + T[9]) / s, z = s / 4;
    }
    ts.transform.rotation = {x, y, z, w};
  }
  tf2_msgs_msg_dds__TFMessage_ tf_msg{};
  lend(tf_msg.transforms, &ts, 1);
  ASSERT_EQ(dds_write(tf, &tf_msg), DDS_RETCODE_OK);

  std::vector<char*> names;
  for (const auto& n : kArmJoints) names.push_back(const_cast<char*>(n.c_str()));
  std::vector<double> posture = kArmPosture;
  posture[0] = 0.2;  // not the native test's posture: this one must come from rt/joint_states
  sensor_msgs_msg_dds__JointState_ js{};
  js.header.frame_id = const_cast<char*>("");
  lend(js.name, names.data(), names.size());
  lend(js.position, posture.data(), posture.size());

  bool served = false, planned_from_ours = false, got_poses = false;
  for (uint32_t shot = 1; shot <= 10 && !(served && planned_from_ours && got_poses); ++shot) {
    ASSERT_EQ(dds_write(joints, &js), DDS_RETCODE_OK);
    std::this_thread::sleep_for(100ms);  // the daemon forwards it to the planner
    const builtin_interfaces_msg_dds__Time_ stamp{1700000200, shot};
    sensor_msgs_msg_dds__Image_ img{};
    img.header = {stamp, const_cast<char*>("camera_depth_optical_frame")};
    img.height = static_cast<uint32_t>(scene_.depth.rows);
    img.width = static_cast<uint32_t>(scene_.depth.cols);
    img.encoding = const_cast<char*>("16UC1");
    img.step = img.width * 2;
    lend(img.data, scene_.depth.data, scene_.depth.total() * 2);
    sensor_msgs_msg_dds__CameraInfo_ ci{};
    ci.header = img.header;
    ci.height = img.height;
    ci.width = img.width;
    ci.distortion_model = const_cast<char*>("plumb_bob");
    std::vector<double> d = scene_.d;
    d.resize(5, 0.0);
    lend(ci.d, d.data(), d.size());
    std::memcpy(ci.k, scene_.k, sizeof ci.k);
    const double r[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    std::memcpy(ci.r, r, sizeof r);
    const double p[12] = {scene_.k[0], 0, scene_.k[2], 0, 0, scene_.k[4], scene_.k[5], 0, 0, 0, 1, 0};
    std::memcpy(ci.p, p, sizeof p);
    ASSERT_EQ(dds_write(info, &ci), DDS_RETCODE_OK);
    ASSERT_EQ(dds_write(image, &img), DDS_RETCODE_OK);
    bool answered = false;
    eventually(
        [&] {
          take_each<graspd_msgs_msg_dds__GraspArray_>(grasps, [&](const graspd_msgs_msg_dds__GraspArray_& g) {
            if (g.header.stamp.sec != stamp.sec || g.header.stamp.nanosec != stamp.nanosec) return;
            answered = true;
            served = g.status == graspd_msgs_msg_dds__GraspArray_Constants_STATUS_OK && g.grasps._length > 0;
            EXPECT_STREQ(g.header.frame_id, "base_link");
          });
          return answered;
        },
        20s);
    take_each<geometry_msgs_msg_dds__PoseArray_>(poses, [&](const geometry_msgs_msg_dds__PoseArray_& a) {
      if (a.header.stamp.sec == stamp.sec && a.header.stamp.nanosec == stamp.nanosec) got_poses = a.poses._length > 0;
    });
    take_each<graspd_msgs_msg_dds__ArmPlanArray_>(plans, [&](const graspd_msgs_msg_dds__ArmPlanArray_& a) {
      if (a.header.stamp.sec != stamp.sec || a.header.stamp.nanosec != stamp.nanosec) return;
      planned_from_ours = std::vector<double>(a.start._buffer, a.start._buffer + a.start._length) == posture;
    });
  }
  EXPECT_TRUE(served) << "no GraspArray with grasps\n" << daemon_log();
  EXPECT_TRUE(got_poses) << "no PoseArray";
  EXPECT_TRUE(planned_from_ours) << "no ArmPlanArray planned from rt/joint_states";
}

// A peer whose reader cannot match graspd's writer is logged by graspd, with the topic's name,
// once: a client built from an IDL whose ResultStatus has a literal graspd's v1 does not (the
// mistake this test suite guards against, made the other way round), and a reader whose QoS asks
// for more than graspd offers.
TEST_F(PublishedWire, GraspdLogsAPeerItCannotMatchOncePerPeerAndTopic) {
  V1Client c;
  ASSERT_TRUE(eventually([&] { return c.ready(); }, 60s)) << daemon_log();
  Process other_enum(std::string(GRASPD_BIN_DIR) + "/test_wire_mismatched_reader",
                     {std::to_string(kDomain), (fs::path(GRASPD_SOURCE_DIR) / "deploy/cyclonedds.xml").string()},
                     dir_ / "mismatched.log");
  Peer durable;
  const dds_entity_t r = durable.reader(&graspd_v1_GraspResult_desc, "graspd/v1/grasp_result", Qos::Latest);
  const auto count = [](const std::string& log, const std::string& what) {
    size_t n = 0;
    std::istringstream lines(log);
    for (std::string line; std::getline(lines, line);)
      if (line.find(what) != std::string::npos && line.find("graspd/v1/grasp_result") != std::string::npos) ++n;
    return n;
  };
  const std::string by_type = "differs from graspd's in its members or enum literals";
  const std::string by_qos = "durability";
  EXPECT_TRUE(eventually([&] { return count(daemon_log(), by_type) > 0 && count(daemon_log(), by_qos) > 0; }, 30s))
      << daemon_log();
  EXPECT_GT(incompatible(r, false), 0u);
  std::this_thread::sleep_for(3s);  // more status periods: still once
  EXPECT_EQ(count(daemon_log(), by_type), 1u) << daemon_log();
  EXPECT_EQ(count(daemon_log(), by_qos), 1u) << daemon_log();
  EXPECT_NE(daemon_log().find("test_wire_mismatched_reader"), std::string::npos) << "the peer is not named";
}

}  // namespace
