// Loading and validating the YAML configuration (config/config.hpp and each component's section).
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "graspd/config/config.hpp"

namespace graspd {
namespace {

/// Writes `text` to a file under the gtest temp dir named after the running test; returns its path.
std::string write_yaml(const std::string& text) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string path =
      ::testing::TempDir() + "graspd_config_" + info->test_suite_name() + "_" + info->name() + ".yaml";
  std::ofstream out(path);
  out << text;
  return path;
}

/// The ConfigError message load_config throws for `text`; fails the test when nothing is thrown.
std::string load_error(const std::string& text) {
  const std::string path = write_yaml(text);
  try {
    load_config(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError for:\n" << text;
  return {};
}

bool mentions(const std::string& message, const std::string& part) { return message.find(part) != std::string::npos; }

// No file: every default as documented, and the defaults pass validation.
TEST(LoadConfig, EmptyPathGivesValidDefaults) {
  const Config c = load_config("");
  EXPECT_TRUE(c.validate().empty());
  EXPECT_DOUBLE_EQ(c.gripper.max_opening, 0.08);
  EXPECT_DOUBLE_EQ(c.gripper.pregrasp_offset, 0.10);
  EXPECT_DOUBLE_EQ(c.gripper.lift_height, 0.07);
  EXPECT_DOUBLE_EQ(c.perception.min_depth, 0.2);
  EXPECT_DOUBLE_EQ(c.perception.max_depth, 2.0);
  EXPECT_DOUBLE_EQ(c.inference.nms.threshold, 0.29);
  EXPECT_DOUBLE_EQ(c.inference.nms.min_distance_px, 4);
  EXPECT_EQ(c.inference.nms.max_proposals, 20);
  EXPECT_EQ(c.inference.proposer, "gpnet");
  EXPECT_TRUE(c.dds.config_file.empty());
}

// Keys in the file replace their defaults (including a nested section); the rest keep theirs.
TEST(LoadConfig, FileOverridesDefaults) {
  const Config c = load_config(write_yaml(
      "gripper:\n"
      "  max_opening: 0.1\n"
      "perception:\n"
      "  average_frames: 5\n"
      "inference:\n"
      "  threads: 4\n"
      "  nms:\n"
      "    threshold: 0.5\n"
      "planner:\n"
      "  publish_colliding: true\n"));
  EXPECT_DOUBLE_EQ(c.gripper.max_opening, 0.1);
  EXPECT_EQ(c.perception.average_frames, 5);
  EXPECT_EQ(c.inference.threads, 4);
  EXPECT_DOUBLE_EQ(c.inference.nms.threshold, 0.5);
  EXPECT_TRUE(c.planner.publish_colliding);
  // Untouched neighbours keep their defaults.
  EXPECT_DOUBLE_EQ(c.gripper.finger_length, 0.05);
  EXPECT_DOUBLE_EQ(c.inference.nms.min_distance_px, 4);
  EXPECT_EQ(c.inference.nms.max_proposals, 20);
}

// An empty file is the defaults.
TEST(LoadConfig, EmptyFileGivesDefaults) {
  const Config c = load_config(write_yaml(""));
  EXPECT_DOUBLE_EQ(c.gripper.max_opening, 0.08);
}

TEST(LoadConfig, MissingFileThrows) {
  const std::string path = ::testing::TempDir() + "graspd_config_does_not_exist.yaml";
  try {
    load_config(path);
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(mentions(e.what(), path)) << e.what();
  }
}

TEST(LoadConfig, UnknownSectionThrowsNamingIt) {
  const std::string m = load_error("grippr:\n  max_opening: 0.1\n");
  EXPECT_TRUE(mentions(m, "unknown section")) << m;
  EXPECT_TRUE(mentions(m, "grippr")) << m;
}

// A section or key written as a list or a map has no name: a ConfigError that says so, not an
// exception past every handler (the fuzzer found it; fuzz/regressions/config/).
TEST(LoadConfig, ASectionOrKeyThatIsAListOrAMapThrows) {
  EXPECT_TRUE(mentions(load_error("[gripper]: 1\n"), "section name must be a plain word"));
  EXPECT_TRUE(mentions(load_error("? {a: 1}\n: 2\n"), "section name must be a plain word"));
  EXPECT_TRUE(mentions(load_error("gripper:\n  [max_opening]: 0.1\n"), "a key must be a plain word"));
}

// A typo in a key is an error, not a silently ignored setting; the message gives the full key.
TEST(LoadConfig, UnknownKeyThrowsNamingIt) {
  const std::string m = load_error("gripper:\n  max_openning: 0.1\n");
  EXPECT_TRUE(mentions(m, "unknown key")) << m;
  EXPECT_TRUE(mentions(m, "gripper.max_openning")) << m;
}

TEST(LoadConfig, UnknownNestedKeyThrowsNamingIt) {
  const std::string m = load_error("inference:\n  nms:\n    thresh: 0.5\n");
  EXPECT_TRUE(mentions(m, "inference.nms.thresh")) << m;
}

TEST(LoadConfig, SectionThatIsNotAMapThrows) {
  const std::string m = load_error("gripper: 0.1\n");
  EXPECT_TRUE(mentions(m, "gripper")) << m;
  EXPECT_TRUE(mentions(m, "map")) << m;
}

TEST(LoadConfig, WrongValueTypeThrowsNamingKey) {
  const std::string m = load_error("gripper:\n  max_opening: wide\n");
  EXPECT_TRUE(mentions(m, "gripper.max_opening")) << m;
}

TEST(LoadConfig, MinDepthAboveMaxDepthIsInvalid) {
  const std::string m = load_error("perception:\n  min_depth: 2.0\n  max_depth: 1.0\n");
  EXPECT_TRUE(mentions(m, "invalid configuration")) << m;
  EXPECT_TRUE(mentions(m, "min_depth")) << m;
  EXPECT_TRUE(mentions(m, "max_depth")) << m;
}

TEST(LoadConfig, UnknownProposerIsInvalid) {
  const std::string m = load_error("inference:\n  proposer: \"nope\"\n");
  EXPECT_TRUE(mentions(m, "inference.proposer")) << m;
  EXPECT_TRUE(mentions(m, "nope")) << m;
}

TEST(LoadConfig, ArmPlanningIsReadAndChecked) {
  const Config c = load_config(write_yaml("planner:\n  arm:\n    enabled: true\n    top_k: 3\n    planner: BiTRRT\n"));
  EXPECT_TRUE(c.planner.arm.enabled);
  EXPECT_EQ(c.planner.arm.top_k, 3);
  EXPECT_EQ(c.planner.arm.planner, "BiTRRT");
  EXPECT_DOUBLE_EQ(c.planner.arm.time_budget_s, 0.5);  // untouched: the default
  EXPECT_FALSE(load_config(write_yaml("")).planner.arm.enabled) << "off unless asked for";
  const std::string m = load_error(
      "planner:\n  arm:\n    top_k: 0\n    planner: AStar\n    motion_resolution: 0.1\n    joint_state_max_age_s: 0\n");
  EXPECT_TRUE(mentions(m, "planner.arm.joint_state_max_age_s")) << m;
  EXPECT_TRUE(mentions(m, "planner.arm.top_k")) << m;
  EXPECT_TRUE(mentions(m, "planner.arm.planner")) << m;
  EXPECT_TRUE(mentions(m, "planner.arm.motion_resolution")) << m;
  EXPECT_TRUE(mentions(load_error("planner:\n  arm:\n    topk: 5\n"), "planner.arm.topk"));
}

// service.workers names the workers the daemon starts; --workers takes the same list.
TEST(LoadConfig, ServiceWorkersAreReadAndChecked) {
  EXPECT_EQ(load_config("").service.workers, (std::vector<std::string>{"perception", "inference", "planner"}));
  EXPECT_EQ(load_config(write_yaml("service:\n  workers: [perception, planner]\n")).service.workers,
            (std::vector<std::string>{"perception", "planner"}));
  EXPECT_TRUE(load_config(write_yaml("service:\n  workers: []\n")).service.workers.empty());
  const std::string unknown = load_error("service:\n  workers: [perception, gpu]\n");
  EXPECT_TRUE(mentions(unknown, "service.workers: unknown worker 'gpu'")) << unknown;
  const std::string twice = load_error("service:\n  workers: [planner, planner]\n");
  EXPECT_TRUE(mentions(twice, "'planner' is named twice")) << twice;
  EXPECT_TRUE(mentions(load_error("service:\n  workers: planner\n"), "service.workers"));
}

TEST(ParseWorkerList, CommaSeparatedNamesOrNone) {
  EXPECT_EQ(parse_worker_list("perception,planner"), (std::vector<std::string>{"perception", "planner"}));
  EXPECT_EQ(parse_worker_list(" inference , planner "), (std::vector<std::string>{"inference", "planner"}));
  EXPECT_TRUE(parse_worker_list("none").empty());
  EXPECT_TRUE(parse_worker_list("").empty());
  for (const char* bad : {"perception,,planner", "perception,gpu", "inference,inference"}) {
    try {
      parse_worker_list(bad);
      ADD_FAILURE() << "no ConfigError for '" << bad << "'";
    } catch (const ConfigError& e) {
      EXPECT_TRUE(mentions(e.what(), std::string("--workers '") + bad + "'")) << e.what();
    }
  }
}

// Every problem is reported at once, one line each.
TEST(LoadConfig, ReportsEveryInvalidValue) {
  const std::string m = load_error("inference:\n  nms:\n    threshold: 1.5\ngripper:\n  close_force: 0\n");
  EXPECT_TRUE(mentions(m, "inference.nms.threshold")) << m;
  EXPECT_TRUE(mentions(m, "gripper.close_force")) << m;
}

TEST(ConfigValidate, FlagsBadValuesDirectly) {
  Config c;
  EXPECT_TRUE(c.validate().empty());
  c.gripper.fingertip_offset = c.gripper.finger_length;  // must be < finger_length
  c.service.heartbeat_timeout_s = c.service.heartbeat_period_s;  // must be > 2 periods
  const auto errors = c.validate();
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_TRUE(mentions(errors[0], "fingertip_offset")) << errors[0];
  EXPECT_TRUE(mentions(errors[1], "heartbeat_timeout_s")) << errors[1];
}

// No dds.config_file: the Cyclone XML compiled in from deploy/cyclonedds.xml.
TEST(ConfigDdsXml, BuiltInWhenNoFileIsGiven) {
  const Config c = load_config("");
  const std::string xml = c.dds_xml();
  EXPECT_TRUE(mentions(xml, "<CycloneDDS")) << xml.substr(0, 200);
  EXPECT_TRUE(mentions(xml, "</CycloneDDS>"));
}

TEST(ConfigDdsXml, ReadsTheNamedFile) {
  const std::string xml_path = ::testing::TempDir() + "graspd_config_custom_cyclone.xml";
  {
    std::ofstream out(xml_path);
    out << "<CycloneDDS><Domain Id=\"7\"/></CycloneDDS>";
  }
  const Config c = load_config(write_yaml("dds:\n  config_file: " + xml_path + "\n"));
  EXPECT_EQ(c.dds.config_file, xml_path);
  EXPECT_EQ(c.dds_xml(), "<CycloneDDS><Domain Id=\"7\"/></CycloneDDS>");
}

TEST(ConfigDdsXml, UnreadableFileThrows) {
  Config c;
  c.dds.config_file = ::testing::TempDir() + "graspd_config_no_such.xml";
  EXPECT_THROW(c.dds_xml(), ConfigError);
}

}  // namespace
}  // namespace graspd

namespace graspd {
namespace {

TEST(LoadConfig, Ros2SectionIsReadAndChecked) {
  const Config c = load_config(write_yaml(
      "ros2:\n  enabled: true\n  image_topic: /head_camera/depth/image_raw\n  base_frame: torso\n"
      "  T_base_camera: [1, 0, 0, 0.1, 0, 1, 0, 0, 0, 0, 1, 1.2, 0, 0, 0, 1]\n"));
  EXPECT_TRUE(c.ros2.enabled);
  EXPECT_EQ(c.ros2.image_topic, "/head_camera/depth/image_raw");
  EXPECT_EQ(c.ros2.base_frame, "torso");
  ASSERT_EQ(c.ros2.T_base_camera.size(), 16u);
  EXPECT_DOUBLE_EQ(c.ros2.T_base_camera[11], 1.2);
  EXPECT_FALSE(Config{}.ros2.enabled) << "off unless asked for";

  Config bad;
  bad.ros2.image_topic = "/camera/depth//image";
  bad.ros2.poses_topic = "/graspd/grasp poses";
  bad.ros2.T_base_camera = {1, 0, 0};
  const auto errors = bad.validate();
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_NE(errors[0].find("ros2.image_topic"), std::string::npos) << errors[0];
  EXPECT_NE(errors[1].find("ros2.poses_topic"), std::string::npos) << errors[1];
  EXPECT_NE(errors[2].find("16 values"), std::string::npos) << errors[2];

  Config scaled;
  scaled.ros2.T_base_camera = {2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 1, 0, 0, 0, 1};
  ASSERT_EQ(scaled.validate().size(), 1u);
  EXPECT_NE(scaled.validate()[0].find("not a rigid transform"), std::string::npos) << scaled.validate()[0];
}

TEST(LoadConfig, ShippedConfigFilesLoad) {
  for (const char* file : {"graspd.yaml", "ros2.yaml", "benchmark.yaml"}) {
    EXPECT_NO_THROW(load_config(std::string(GRASPD_SOURCE_DIR) + "/deploy/" + file)) << file;
  }
  EXPECT_TRUE(load_config(std::string(GRASPD_SOURCE_DIR) + "/deploy/ros2.yaml").ros2.enabled);
}

}  // namespace
}  // namespace graspd
