// graspd-fastdds-client, a client on another DDS stack that shares only idl/*.idl with graspd,
// against the real daemon: the contract is the IDL, not our library.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "command_line.hpp"
#include "daemon_fixture.hpp"
#include "graspd/testing/scenes.hpp"

namespace graspd::integration {
namespace {

using nlohmann::json;

// A Fast DDS participant announces no domain id, and graspd's Cyclone takes discovery from any
// socket it holds, its transmit socket on a kernel-chosen port too (docs/dds.md "Domains and
// ports"). A domain at most 100 keeps every port of these clients below the ephemeral range
// (32768 and up), where no process of another test's domain can be holding one.
constexpr uint32_t kDomain = 91;
constexpr uint32_t kDomainWithoutGraspd = 92;  // no test starts graspd on it

std::string fastdds_client() { return bin_dir() + "/graspd-fastdds-client"; }

void expect_near_all(const json& a, const json& b, double tolerance, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (size_t i = 0; i < a.size(); ++i)
    EXPECT_NEAR(a[i].get<double>(), b[i].get<double>(), tolerance) << what << "[" << i << "]";
}

class FastDdsClient : public DaemonTest {};

TEST_F(FastDdsClient, NativeFrameGetsTheSameGraspsAsGraspctl) {
  start(kDomain);
  const RequestFiles files = write_request_files(scratch_dir(), testing::make_request(testing::named_scene("box"), {}));
  const std::string args =
      " --domain " + std::to_string(kDomain) + " --depth " + files.depth + " --camera " + files.camera;

  const CommandRun cyclone = run_command(bin_dir() + "/graspctl request --json --timeout 30" + args);
  ASSERT_EQ(cyclone.exit_code, 0) << cyclone.out << cyclone.err;
  const CommandRun fastdds = run_command(fastdds_client() + " native --timeout 30" + args);
  ASSERT_EQ(fastdds.exit_code, 0) << fastdds.out << fastdds.err;

  const json expected = json::parse(cyclone.out);
  const json got = json::parse(fastdds.out);
  EXPECT_EQ(expected.at("status"), "ok");
  EXPECT_EQ(got.at("status"), "ok");
  EXPECT_EQ(got.at("error"), "");
  EXPECT_TRUE(got.at("timing_ms").contains("service_total")) << fastdds.out;
  // graspctl's result JSON, key for key.
  for (const auto& [key, value] : expected.items()) EXPECT_TRUE(got.contains(key)) << "missing " << key;
  const json& want = expected.at("grasps");
  const json& have = got.at("grasps");
  ASSERT_GT(want.size(), 0u);
  ASSERT_EQ(have.size(), want.size());
  // The proposer on the same frame (no averaging: perception.average_frames 1) is deterministic.
  for (size_t i = 0; i < want.size(); ++i) {
    const std::string g = "grasp " + std::to_string(i) + " ";
    for (const auto& [key, value] : want[i].items()) EXPECT_TRUE(have[i].contains(key)) << g << "missing " << key;
    expect_near_all(have[i].at("position"), want[i].at("position"), 1e-6, g + "position");
    expect_near_all(have[i].at("orientation"), want[i].at("orientation"), 1e-6, g + "orientation");
    expect_near_all(have[i].at("position_camera"), want[i].at("position_camera"), 1e-6, g + "position_camera");
    EXPECT_EQ(have[i].at("pixel"), want[i].at("pixel")) << g;
    EXPECT_NEAR(have[i].at("width").get<double>(), want[i].at("width").get<double>(), 1e-9) << g;
  }
}

// A named service (graspd --service) is a DDS partition, which a client on another stack sets on its
// publisher and subscriber (docs/deploy.md "Several daemons on one domain").
TEST_F(FastDdsClient, NativeFrameReachesTheNamedServiceOfItsPartitionOnly) {
  constexpr uint32_t kNamedDomain = 93;
  start(kNamedDomain, {}, "", "robot-a");
  const RequestFiles files = write_request_files(scratch_dir(), testing::make_request(testing::named_scene("box"), {}));
  const std::string args =
      " --domain " + std::to_string(kNamedDomain) + " --depth " + files.depth + " --camera " + files.camera;
  const CommandRun named = run_command(fastdds_client() + " native --timeout 30 --service robot-a" + args);
  ASSERT_EQ(named.exit_code, 0) << named.out << named.err;
  EXPECT_EQ(json::parse(named.out).at("status"), "ok") << named.out;
  const CommandRun unnamed = run_command(fastdds_client() + " native --timeout 3" + args);
  EXPECT_NE(unnamed.exit_code, 0) << unnamed.out;
  EXPECT_NE(unnamed.err.find("no graspd on DDS domain 93 within"), std::string::npos) << unnamed.err;
  auto s = client().status(std::chrono::seconds(5), true);
  ASSERT_TRUE(s) << s.error();
  EXPECT_EQ(s->requests_received, 1u) << "the frame without the partition reached graspd";
}

constexpr uint32_t kRos2Domain = 94;
constexpr uint32_t kRos2MissingTfDomain = 95;

/// The poses of graspctl's result JSON ([x,y,z], [w,x,y,z]) against a PoseArray's, to 1e-6.
void expect_same_poses(const json& graspctl_grasps, const json& poses) {
  ASSERT_GT(graspctl_grasps.size(), 0u);
  ASSERT_EQ(poses.size(), graspctl_grasps.size());
  for (size_t i = 0; i < poses.size(); ++i) {
    const std::string g = "pose " + std::to_string(i) + " ";
    expect_near_all(poses[i].at("position"), graspctl_grasps[i].at("position"), 1e-6, g + "position");
    expect_near_all(poses[i].at("orientation"), graspctl_grasps[i].at("orientation"), 1e-6, g + "orientation");
  }
}

TEST_F(FastDdsClient, Ros2CameraGetsGraspctlsGraspsAsAPoseArray) {
  start(kRos2Domain, {"--config", std::string(GRASPD_SOURCE_DIR) + "/deploy/ros2.yaml"});
  const RequestFiles files = write_request_files(scratch_dir(), testing::make_request(testing::named_scene("box"), {}));
  const std::string args =
      " --domain " + std::to_string(kRos2Domain) + " --depth " + files.depth + " --camera " + files.camera;
  const CommandRun cyclone = run_command(bin_dir() + "/graspctl request --json --timeout 30" + args);
  ASSERT_EQ(cyclone.exit_code, 0) << cyclone.out << cyclone.err;
  const json expected = json::parse(cyclone.out).at("grasps");

  // Latched TF with the Fast DDS profile a ROS 2 node on rmw_fastrtps is given (docs/ros2.md), and
  // TF on rt/tf with the client's own transport settings.
  const std::string profile = " --profile " + std::string(GRASPD_SOURCE_DIR) + "/deploy/fastdds-loopback.xml";
  for (const std::string& options : {" --tf static" + profile, std::string(" --tf dynamic")}) {
    SCOPED_TRACE(options);
    const CommandRun ros2 = run_command(fastdds_client() + " ros2 --timeout 30" + options + args);
    ASSERT_EQ(ros2.exit_code, 0) << ros2.out << ros2.err;
    const json got = json::parse(ros2.out);
    EXPECT_EQ(got.at("status"), "ok");
    EXPECT_EQ(got.at("frame_id"), "base_link");
    expect_same_poses(expected, got.at("poses"));
    // The GraspArray carries the same grasps with what a PoseArray cannot say.
    ASSERT_EQ(got.at("grasps").size(), expected.size());
    for (size_t i = 0; i < expected.size(); ++i) {
      EXPECT_NEAR(got.at("grasps")[i].at("width").get<double>(), expected[i].at("width").get<double>(), 1e-9);
      EXPECT_EQ(got.at("grasps")[i].at("pixel"), expected[i].at("pixel"));
    }
  }
}

TEST_F(FastDdsClient, Ros2CameraWithoutTransformIsCountedAndTheServiceKeepsServing) {
  start(kRos2MissingTfDomain, {"--config", std::string(GRASPD_SOURCE_DIR) + "/deploy/ros2.yaml"});
  const RequestFiles files = write_request_files(scratch_dir(), testing::make_request(testing::named_scene("box"), {}));
  const std::string args =
      " --domain " + std::to_string(kRos2MissingTfDomain) + " --depth " + files.depth + " --camera " + files.camera;

  const CommandRun missing = run_command(fastdds_client() + " ros2 --timeout 30 --tf none" + args);
  EXPECT_EQ(missing.exit_code, 1) << missing.out << missing.err;
  const json refused = json::parse(missing.out);
  EXPECT_EQ(refused.at("status"), "invalid_input");
  EXPECT_NE(refused.at("message").get<std::string>().find("no transform"), std::string::npos) << missing.out;
  EXPECT_TRUE(refused.at("poses").empty());

  // The daemon publishes its status every second and soon after a change.
  json s;
  eventually(
      [&] {
        const CommandRun status =
            run_command(bin_dir() + "/graspctl status --json --domain " + std::to_string(kRos2MissingTfDomain));
        EXPECT_EQ(status.exit_code, 0) << status.err;
        s = status.exit_code == 0 ? json::parse(status.out) : json::object();
        return s.contains("ros2") && s.at("ros2").at("no_transform").get<int>() >= 1;
      },
      std::chrono::seconds(10));
  ASSERT_TRUE(s.contains("ros2")) << s.dump();
  EXPECT_GE(s.at("ros2").at("no_transform").get<int>(), 1) << s.dump();
  EXPECT_GE(s.at("results_error").get<int>(), 1) << s.dump();
  EXPECT_TRUE(s.at("ready").get<bool>());

  const CommandRun served = run_command(fastdds_client() + " ros2 --timeout 30 --tf static" + args);
  ASSERT_EQ(served.exit_code, 0) << served.out << served.err;
  EXPECT_FALSE(json::parse(served.out).at("poses").empty());
}

TEST(FastDdsClientAlone, NativeTimesOutWhenNoGraspdAnswers) {
  const RequestFiles files = write_request_files(scratch_dir(), testing::make_request(testing::named_scene("box"), {}));
  const double timeout_s = 2.0;
  const CommandRun r =
      run_command(fastdds_client() + " native --domain " + std::to_string(kDomainWithoutGraspd) + " --timeout " +
                  std::to_string(timeout_s) + " --depth " + files.depth + " --camera " + files.camera);
  EXPECT_EQ(r.exit_code, 3) << r.err;  // 3 = timeout
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find("no graspd on DDS domain " + std::to_string(kDomainWithoutGraspd)), std::string::npos) << r.err;
  EXPECT_LT(r.seconds, timeout_s + 3.0);  // the timeout, plus start-up and shutdown
}

}  // namespace
}  // namespace graspd::integration
