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

constexpr uint32_t kDomain = 116;
constexpr uint32_t kDomainWithoutGraspd = 120;  // no test starts graspd on it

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
  // The analytic proposer on the same frame (no averaging: perception.average_frames 1) is deterministic.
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
