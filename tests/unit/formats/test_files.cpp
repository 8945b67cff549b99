// The files graspctl reads and writes (client/files.hpp): camera JSON, depth images, result JSON
// (README.md "Using the service") and the overlay image.
#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <octomap/OcTree.h>
#include <opencv2/imgcodecs.hpp>

#include "graspd/formats/files.hpp"
#include "graspd/formats/overlay.hpp"

namespace graspd::formats {
namespace {

using nlohmann::json;

/// A path under the gtest temp dir, unique to the running test.
std::string temp_path(const std::string& suffix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return ::testing::TempDir() + "graspd_files_" + info->test_suite_name() + "_" + info->name() + suffix;
}

std::string write_text(const std::string& suffix, const std::string& text) {
  const std::string path = temp_path(suffix);
  std::ofstream(path) << text;
  return path;
}

bool mentions(const std::string& message, const std::string& part) { return message.find(part) != std::string::npos; }

/// The camera JSON of README.md, with T_base_camera looking down from 1 m.
json camera_json() {
  return {{"width", 64},
          {"height", 48},
          {"K", {50.0, 0.0, 32.0, 0.0, 51.0, 24.0, 0.0, 0.0, 1.0}},
          {"D", {0.01, -0.02, 0.0, 0.0, 0.003}},
          {"depth_unit", 0.001},
          {"T_base_camera", {{1, 0, 0, 0.1}, {0, -1, 0, 0.2}, {0, 0, -1, 1.0}, {0, 0, 0, 1}}}};
}

std::string camera_error(const json& j) {
  const auto c = read_camera_file(write_text(".json", j.dump()));
  if (c) {
    ADD_FAILURE() << "camera accepted: " << j.dump();
    return {};
  }
  return c.error();
}

CameraInfo test_camera() {
  CameraInfo c;
  c.width = 64;
  c.height = 48;
  c.k = {50, 0, 32, 0, 50, 24, 0, 0, 1};
  return c;
}

TEST(CameraFile, ReadsEveryField) {
  const auto c = read_camera_file(write_text(".json", camera_json().dump(2)));
  ASSERT_TRUE(c) << c.error();
  EXPECT_EQ(c->width, 64);
  EXPECT_EQ(c->height, 48);
  const std::array<double, 9> k{50, 0, 32, 0, 51, 24, 0, 0, 1};
  EXPECT_EQ(c->k, k);
  EXPECT_EQ(c->d, (std::vector<double>{0.01, -0.02, 0.0, 0.0, 0.003}));
  EXPECT_DOUBLE_EQ(c->depth_unit, 0.001);
  // Row-major: the first row is [1 0 0 0.1], translation in the last column.
  EXPECT_TRUE(c->T_base_camera.translation().isApprox(Eigen::Vector3d(0.1, 0.2, 1.0)));
  EXPECT_DOUBLE_EQ(c->T_base_camera.linear()(1, 1), -1.0);
  EXPECT_DOUBLE_EQ(c->T_base_camera.linear()(2, 2), -1.0);
}

// Width and height must be whole pixel counts: 1e96 (which the fuzzer sent) or 32.5 is refused with
// a message, not converted (undefined behaviour).
TEST(CameraFile, DimensionsThatAreNotPixelCountsAreRefused) {
  for (const char* height : {"2.4e96", "24.5", "-24", "\"24\""}) {
    json j = camera_json();
    j["height"] = json::parse(height);
    const auto c = read_camera_file(write_text(".json", j.dump()));
    ASSERT_FALSE(c) << height;
    EXPECT_NE(c.error().find("whole numbers of pixels"), std::string::npos) << c.error();
  }
}

// Optional keys default: no D, plumb_bob, mm, identity pose.
TEST(CameraFile, OptionalKeysDefault) {
  json j = camera_json();
  j.erase("D");
  j.erase("depth_unit");
  j.erase("T_base_camera");
  const auto c = read_camera_file(write_text(".json", j.dump()));
  ASSERT_TRUE(c) << c.error();
  EXPECT_TRUE(c->d.empty());
  EXPECT_EQ(c->distortion_model, "plumb_bob");
  EXPECT_DOUBLE_EQ(c->depth_unit, 0.001);
  EXPECT_TRUE(c->T_base_camera.isApprox(Eigen::Isometry3d::Identity()));
}

// camera_to_json writes what read_camera_file reads.
TEST(CameraFile, JsonRoundTrip) {
  CameraInfo c = test_camera();
  c.d = {0.1, 0.2, 0.0, 0.0, 0.0};
  c.depth_unit = 0.0001;
  c.T_base_camera.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).toRotationMatrix();
  c.T_base_camera.translation() = Eigen::Vector3d(0.5, -0.1, 0.9);
  const auto back = read_camera_file(write_text(".json", camera_to_json(c).dump()));
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(back->width, c.width);
  EXPECT_EQ(back->height, c.height);
  EXPECT_EQ(back->k, c.k);
  EXPECT_EQ(back->d, c.d);
  EXPECT_EQ(back->distortion_model, c.distortion_model);
  EXPECT_DOUBLE_EQ(back->depth_unit, c.depth_unit);
  EXPECT_TRUE(back->T_base_camera.matrix().isApprox(c.T_base_camera.matrix()));
}

TEST(CameraFile, KWithEightValuesIsRejected) {
  json j = camera_json();
  j["K"] = {50.0, 0.0, 32.0, 0.0, 50.0, 24.0, 0.0, 0.0};
  const std::string e = camera_error(j);
  EXPECT_TRUE(mentions(e, "K must have 9 values")) << e;
}

TEST(CameraFile, TNot4x4IsRejected) {
  json j = camera_json();
  j["T_base_camera"] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  std::string e = camera_error(j);
  EXPECT_TRUE(mentions(e, "T_base_camera must be 4x4")) << e;
  j["T_base_camera"] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1}, {0, 0, 0, 1}};  // one short row
  e = camera_error(j);
  EXPECT_TRUE(mentions(e, "T_base_camera must be 4x4")) << e;
}

TEST(CameraFile, MissingWidthIsRejected) {
  json j = camera_json();
  j.erase("width");
  const std::string e = camera_error(j);
  EXPECT_TRUE(mentions(e, "width")) << e;
}

TEST(CameraFile, UnreadableOrNotJsonIsRejected) {
  const std::string missing = temp_path(".missing.json");
  const auto a = read_camera_file(missing);
  ASSERT_FALSE(a);
  EXPECT_TRUE(mentions(a.error(), missing)) << a.error();

  const std::string path = write_text(".json", "{\"width\": 64,");
  const auto b = read_camera_file(path);
  ASSERT_FALSE(b);
  EXPECT_TRUE(mentions(b.error(), path)) << b.error();
}

TEST(DepthImage, Reads16BitPng) {
  cv::Mat1w mm(48, 64, static_cast<uint16_t>(600));
  mm(3, 4) = 0;
  mm(10, 20) = 65000;
  const std::string path = temp_path(".png");
  ASSERT_TRUE(cv::imwrite(path, mm));
  const auto img = read_depth_image(path);
  ASSERT_TRUE(img) << img.error();
  ASSERT_EQ(img->type(), CV_16UC1);
  ASSERT_EQ(img->size(), cv::Size(64, 48));
  EXPECT_EQ(img->at<uint16_t>(0, 0), 600);
  EXPECT_EQ(img->at<uint16_t>(3, 4), 0);
  EXPECT_EQ(img->at<uint16_t>(10, 20), 65000);
}

TEST(DepthImage, Reads32BitFloatTiff) {
  cv::Mat1f m(48, 64, 0.75f);
  m(5, 6) = 1.25f;
  m(7, 8) = std::numeric_limits<float>::quiet_NaN();
  const std::string path = temp_path(".tiff");
  ASSERT_TRUE(cv::imwrite(path, m));
  const auto img = read_depth_image(path);
  ASSERT_TRUE(img) << img.error();
  ASSERT_EQ(img->type(), CV_32FC1);
  EXPECT_FLOAT_EQ(img->at<float>(0, 0), 0.75f);
  EXPECT_FLOAT_EQ(img->at<float>(5, 6), 1.25f);
  EXPECT_TRUE(std::isnan(img->at<float>(7, 8)));
}

TEST(DepthImage, RejectsColourPng) {
  const cv::Mat3b colour(48, 64, cv::Vec3b(10, 20, 30));
  const std::string path = temp_path(".png");
  ASSERT_TRUE(cv::imwrite(path, colour));
  const auto img = read_depth_image(path);
  ASSERT_FALSE(img);
  EXPECT_TRUE(mentions(img.error(), "3 channels")) << img.error();
}

TEST(DepthImage, Rejects8BitGreyPng) {
  const cv::Mat1b grey(48, 64, static_cast<uint8_t>(100));
  const std::string path = temp_path(".png");
  ASSERT_TRUE(cv::imwrite(path, grey));
  const auto img = read_depth_image(path);
  ASSERT_FALSE(img);
  EXPECT_TRUE(mentions(img.error(), "16-bit")) << img.error();
}

TEST(DepthImage, MissingFileIsAnError) {
  const std::string path = temp_path(".none.png");
  const auto img = read_depth_image(path);
  ASSERT_FALSE(img);
  EXPECT_TRUE(mentions(img.error(), path)) << img.error();
}

// write_depth_png stores millimetres, rounded; no reading (NaN, Inf, <= 0) becomes 0; far is clamped.
TEST(DepthImage, WritePngRoundTripInMillimetres) {
  cv::Mat1f m(4, 4, 0.6f);
  m(0, 1) = 0.0125f;
  m(0, 2) = std::numeric_limits<float>::quiet_NaN();
  m(0, 3) = -0.3f;
  m(1, 0) = std::numeric_limits<float>::infinity();
  m(1, 1) = 80.0f;
  m(1, 2) = 1.2344f;
  const std::string path = temp_path(".png");
  ASSERT_TRUE(write_depth_png(path, m));
  const auto img = read_depth_image(path);
  ASSERT_TRUE(img) << img.error();
  ASSERT_EQ(img->type(), CV_16UC1);
  const cv::Mat1w mm = *img;
  EXPECT_EQ(mm(0, 0), 600);
  EXPECT_EQ(mm(0, 1), 13);
  EXPECT_EQ(mm(0, 2), 0);
  EXPECT_EQ(mm(0, 3), 0);
  EXPECT_EQ(mm(1, 0), 0);
  EXPECT_EQ(mm(1, 1), 65535);
  EXPECT_EQ(mm(1, 2), 1234);

  // And back to metres, 0 = no reading.
  const cv::Mat1f metres = depth_in_metres(*img, 0.001);
  EXPECT_FLOAT_EQ(metres(0, 0), 0.6f);
  EXPECT_TRUE(std::isnan(metres(0, 2)));
}

/// One grasp: base rotation 90 deg about z, camera rotation 90 deg about x.
Result one_grasp_result() {
  GraspProposal g;
  g.T_base_grasp.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  g.T_base_grasp.translation() = Eigen::Vector3d(0.4, -0.1, 0.05);
  g.T_camera_grasp.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  g.T_camera_grasp.translation() = Eigen::Vector3d(0.01, 0.02, 0.6);
  g.contact_base = Eigen::Vector3d(0.4, -0.12, 0.05);
  g.contact_camera = Eigen::Vector3d(-0.01, 0.02, 0.6);
  g.width = 0.04;
  g.confidence = 0.9;
  g.u = 20;
  g.v = 30;
  g.collision_free = true;
  Result r;
  r.request_id = 42;
  r.ok = true;
  r.status = "ok";
  r.grasps = {g};
  r.timings_ms = {{"perception", 1.5}, {"inference", 20.0}};
  return r;
}

void expect_array(const json& j, const std::vector<double>& expected, const char* key) {
  ASSERT_TRUE(j.is_array()) << key << ": " << j.dump();
  ASSERT_EQ(j.size(), expected.size()) << key << ": " << j.dump();
  for (size_t i = 0; i < expected.size(); ++i) EXPECT_NEAR(j[i].get<double>(), expected[i], 1e-9) << key << "[" << i << "]";
}

// The result JSON has README.md's keys and values, quaternions [w, x, y, z].
TEST(ResultJson, OneGraspHasDesignKeys) {
  const json j = result_to_json(one_grasp_result());
  EXPECT_EQ(j.at("status"), "ok");
  EXPECT_EQ(j.at("error"), "");
  EXPECT_EQ(j.at("request_id").get<uint64_t>(), 42u);
  ASSERT_EQ(j.at("grasps").size(), 1u);
  const json& g = j.at("grasps")[0];
  const double h = std::sqrt(0.5);
  expect_array(g.at("position"), {0.4, -0.1, 0.05}, "position");
  expect_array(g.at("orientation"), {h, 0, 0, h}, "orientation");  // w first
  EXPECT_DOUBLE_EQ(g.at("width").get<double>(), 0.04);
  EXPECT_DOUBLE_EQ(g.at("confidence").get<double>(), 0.9);
  expect_array(g.at("contact"), {0.4, -0.12, 0.05}, "contact");
  EXPECT_EQ(g.at("pixel"), json({20, 30}));
  expect_array(g.at("position_camera"), {0.01, 0.02, 0.6}, "position_camera");
  expect_array(g.at("orientation_camera"), {h, h, 0, 0}, "orientation_camera");
  const json& t = j.at("timing_ms");
  EXPECT_DOUBLE_EQ(t.at("perception").get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(t.at("inference").get<double>(), 20.0);
}

// With arm plans: each planned grasp's status; a reachable one's three trajectories, an
// unreachable one's reason; no "arm" key without them.
TEST(ResultJson, ArmPlansShowEachGraspsPlan) {
  Result r = one_grasp_result();
  EXPECT_FALSE(result_to_json(r).contains("arm"));
  EXPECT_EQ(arm_plan_of(r, 0), nullptr);
  ArmPlans arm;
  arm.robot = "tiago_like.yaml";
  arm.joint_names = {"a", "b"};
  arm.start = {0.1, 0.2};
  ArmPlanInfo reachable;
  reachable.status = "planned";
  reachable.planning_ms = 12.5;
  reachable.to_pregrasp = {{"a", "b"}, {{0.0, {0.1, 0.2}, {0, 0}}, {1.5, {0.3, 0.4}, {0, 0}}}};
  reachable.approach = reachable.lift = reachable.to_pregrasp;
  ArmPlanInfo blocked;
  blocked.grasp = 1;
  blocked.status = "grasp_collides";
  blocked.reason = "at the grasp arm_4_link touches the map";
  arm.plans = {reachable, blocked};
  r.arm = arm;
  const json j = result_to_json(r);
  ASSERT_TRUE(j.contains("arm"));
  EXPECT_EQ(j["arm"]["robot"], "tiago_like.yaml");
  EXPECT_EQ(j["arm"]["joint_names"], json({"a", "b"}));
  ASSERT_EQ(j["arm"]["plans"].size(), 2u);
  const json& first = j["arm"]["plans"][0];
  EXPECT_EQ(first["grasp"], 0);
  EXPECT_EQ(first["reachable"], true);
  EXPECT_DOUBLE_EQ(first["planning_ms"].get<double>(), 12.5);
  ASSERT_EQ(first["to_pregrasp"]["points"].size(), 2u);
  EXPECT_DOUBLE_EQ(first["to_pregrasp"]["points"][1]["time"].get<double>(), 1.5);
  expect_array(first["lift"]["points"][1]["positions"], {0.3, 0.4}, "positions");
  EXPECT_FALSE(first.contains("reason"));
  const json& second = j["arm"]["plans"][1];
  EXPECT_EQ(second["reachable"], false);
  EXPECT_EQ(second["status"], "grasp_collides");
  EXPECT_EQ(second["reason"], "at the grasp arm_4_link touches the map");
  EXPECT_FALSE(second.contains("to_pregrasp"));
  ASSERT_NE(arm_plan_of(r, 1), nullptr);
  EXPECT_EQ(arm_plan_of(r, 1)->status, "grasp_collides");
  EXPECT_EQ(arm_plan_of(r, 2), nullptr);
}

TEST(ResultJson, ErrorResult) {
  Result r;
  r.request_id = 7;
  r.ok = false;
  r.status = "invalid_frame";
  r.message = "image has zero size (0x0)";
  const json j = result_to_json(r);
  EXPECT_EQ(j.at("status"), "error");
  EXPECT_EQ(j.at("error"), "image has zero size (0x0)");
  EXPECT_EQ(j.at("request_id").get<uint64_t>(), 7u);
  EXPECT_TRUE(j.at("grasps").is_array());
  EXPECT_TRUE(j.at("grasps").empty());
  EXPECT_TRUE(j.at("timing_ms").is_object());
}

// The overlay is a colour image of the depth's size; the grasp is drawn on it (its visible
// contact as a red dot), away from the caption.
TEST(Overlay, DrawsGraspsOnDepthSizedImage) {
  cv::Mat1w depth(48, 64, static_cast<uint16_t>(600));
  depth(cv::Rect(50, 40, 10, 5)).setTo(0);  // no reading: black
  const CameraInfo camera = test_camera();
  Result none;
  none.ok = true;
  const Result one = one_grasp_result();

  const cv::Mat3b plain = draw_overlay(depth, camera, none);
  const cv::Mat3b drawn = draw_overlay(depth, camera, one);
  ASSERT_EQ(drawn.size(), cv::Size(64, 48));
  EXPECT_EQ(drawn.channels(), 3);
  ASSERT_EQ(plain.size(), drawn.size());
  EXPECT_EQ(plain(42, 55), cv::Vec3b(0, 0, 0));
  EXPECT_NE(plain(30, 10), cv::Vec3b(0, 0, 0));  // a reading in range is coloured

  EXPECT_EQ(drawn(30, 20), cv::Vec3b(0, 0, 255));  // contact pixel (u 20, v 30), BGR red
  cv::Mat diff;
  cv::absdiff(plain, drawn, diff);
  const cv::Mat below_caption = diff(cv::Rect(0, 26, 64, 22)).clone();
  EXPECT_GT(cv::countNonZero(below_caption.reshape(1)), 0);
}

}  // namespace
}  // namespace graspd::formats

namespace graspd::formats {
namespace {

/// Pixels of exactly one colour.
int count_colour(const cv::Mat3b& image, const cv::Vec3b& colour) {
  int n = 0;
  for (int r = 0; r < image.rows; ++r)
    for (int c = 0; c < image.cols; ++c) n += image(r, c) == colour;
  return n;
}

// With the kept map a frame was planned in, the overlay shows what it knew of the gripper's space
// around each grasp: unknown space violet, occupied orange, seen-free space not at all.
TEST(Overlay, ShowsWhatTheMapKnewAroundEachGrasp) {
  CameraInfo camera;
  camera.width = 320;
  camera.height = 240;
  camera.k = {300, 0, 160, 0, 300, 120, 0, 0, 1};
  const cv::Mat1w depth(240, 320, static_cast<uint16_t>(700));
  Result r;
  r.ok = true;
  GraspProposal g;  // 0.6 m ahead of the camera, approaching along its optical axis
  g.T_camera_grasp.translation() = Eigen::Vector3d(0, 0, 0.6);
  g.T_base_grasp.translation() = Eigen::Vector3d(0.5, 0, 0.3);
  g.width = 0.04;
  g.u = 160;
  g.v = 120;
  r.grasps.push_back(g);
  const auto fill = [](octomap::OcTree& map, bool occupied) {
    for (double x = 0.46; x <= 0.54; x += 0.005)
      for (double y = -0.02; y <= 0.02; y += 0.005)
        for (double z = 0.23; z <= 0.32; z += 0.005) map.updateNode(x, y, z, occupied);
  };

  const octomap::OcTree unknown(0.01);
  const cv::Mat3b blind = draw_overlay(depth, camera, r, unknown);
  EXPECT_GT(count_colour(blind, kOverlayUnknown), 50);
  EXPECT_EQ(count_colour(blind, kOverlayOccupied), 0);

  octomap::OcTree occupied(0.01);
  fill(occupied, true);
  const cv::Mat3b full = draw_overlay(depth, camera, r, occupied);
  EXPECT_GT(count_colour(full, kOverlayOccupied), 50);
  EXPECT_EQ(count_colour(full, kOverlayUnknown), 0);

  octomap::OcTree seen(0.01);
  fill(seen, false);
  const cv::Mat3b clear = draw_overlay(depth, camera, r, seen);
  EXPECT_EQ(count_colour(clear, kOverlayOccupied), 0);
  EXPECT_EQ(count_colour(clear, kOverlayUnknown), 0);
  const cv::Mat3b plain = draw_overlay(depth, camera, r);
  cv::Mat diff;
  cv::absdiff(plain(cv::Rect(0, 48, 320, 192)), clear(cv::Rect(0, 48, 320, 192)), diff);
  EXPECT_EQ(cv::countNonZero(diff.reshape(1)), 0) << "seen-free space adds nothing below the legend";

  // The map travels as graspctl map save writes it.
  std::ostringstream bt(std::ios::binary);
  occupied.writeBinaryConst(bt);
  const std::string bytes = bt.str();
  const auto back = read_octree(std::vector<uint8_t>(bytes.begin(), bytes.end()));
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(count_colour(draw_overlay(depth, camera, r, **back), kOverlayOccupied), count_colour(full, kOverlayOccupied));
  EXPECT_FALSE(read_octree({1, 2, 3}));
}

}  // namespace
}  // namespace graspd::formats
