// graspd end to end over DDS: real daemon, real workers, real client, exact test frames.
#include <algorithm>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "command_line.hpp"
#include "daemon_fixture.hpp"
#include "graspd/bench/pipeline.hpp"
#include "graspd/common/config.hpp"
#include "graspd/common/dds.hpp"
#include "graspd/common/topics.hpp"
#include "graspd/common/worker.hpp"
#include "graspd/testing/scenes.hpp"
#include "graspd/testing/scratch_dir.hpp"

#include <opencv2/imgproc.hpp>

namespace graspd::integration {
namespace {

using namespace std::chrono_literals;
using testing::make_request;
using testing::named_scene;

class Service : public DaemonTest {};

TEST_F(Service, BoxOnATableGetsAGraspAcrossAFittingFacePair) {
  start(101);
  const double yaw = 0.35;
  auto result = client().request(make_request(named_scene("box", yaw), {}), 20s);
  ASSERT_TRUE(result) << result.error();
  ASSERT_TRUE(result->ok) << result->message;
  ASSERT_FALSE(result->grasps.empty());
  const auto& best = result->grasps.front();
  EXPECT_TRUE(best.collision_free);
  EXPECT_LE(best.T_base_grasp.linear().col(2).z(), 0.1) << "approach from below the table";
  const Eigen::Matrix3d axes = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  // One of the three best grasps closes across a pair of the box's faces: its closing axis within
  // 25 deg of a face normal, its width that face pair's (the network's widths: 11.5 mm off on
  // held-out scenes), its fingertips (gripper.fingertip_offset past the TCP along the approach) in
  // the box with 1 mm of slack. The shipped model's best grasp in the 5 mm map closes low on the
  // box's edge, 36 deg off; the next one from above on the top of its sides, the TCP a few
  // millimetres above the top face (docs/benchmarks.md, "a 5 mm frame map").
  std::ostringstream tried;
  bool across_faces = false;
  for (size_t i = 0; i < std::min<size_t>(3, result->grasps.size()) && !across_faces; ++i) {
    const auto& g = result->grasps[i];
    if (!g.collision_free) break;
    const Eigen::Vector3d tcp = axes.transpose() * (g.T_base_grasp.translation() - Eigen::Vector3d(0, 0, 0.05));
    const Eigen::Vector3d approach = axes.transpose() * g.T_base_grasp.linear().col(2);
    const Eigen::Vector3d tips = tcp + GripperConfig{}.fingertip_offset * approach;
    const Eigen::Vector3d x_local = axes.transpose() * g.T_base_grasp.linear().col(0);
    int axis;
    x_local.cwiseAbs().maxCoeff(&axis);
    const double off = std::acos(std::min(1.0, std::abs(x_local[axis])));
    const double face_distance = axis == 0 ? 0.05 : axis == 1 ? 0.07 : 0.10;
    across_faces = (tips.cwiseAbs().array() <= Eigen::Array3d(0.026, 0.036, 0.051)).all() && off < 25 * M_PI / 180 &&
                   std::abs(g.width - face_distance) <= 0.01;
    tried << "\n  grasp " << i << ": TCP " << tcp.transpose() << ", approach " << approach.transpose() << ", "
          << off * 180 / M_PI << " deg off the faces of axis " << axis << ", width " << g.width;
  }
  EXPECT_TRUE(across_faces) << tried.str();
  // Both frames describe the same grasp.
  const Eigen::Isometry3d T_base_camera = make_request(named_scene("box", yaw), {}).camera.T_base_camera;
  EXPECT_LT(((T_base_camera * best.T_camera_grasp).matrix() - best.T_base_grasp.matrix()).norm(), 1e-6);
  // Stage timings of every worker and the daemon come back.
  std::set<std::string> stages;
  for (const auto& [stage, ms] : result->timings_ms) stages.insert(stage);
  for (const char* s : {"perception", "inference", "planner", "service_total"}) EXPECT_TRUE(stages.count(s)) << s;
  EXPECT_FALSE(result->arm) << "arm planning is off by default";
  EXPECT_FALSE(stages.count("arm_planning"));
}

// With perception.map kept, the frames of a stream are planned in the stream's map (the planner
// ray-casts each into it: its "scene_map" stage), frames without a stream in their own, and a
// frame whose camera jumped is served against its own map, not fused.
TEST_F(Service, KeptMapTakesInTheFramesOfAStreamOnly) {
  const auto config = testing::scratch_dir() / "kept.yaml";
  std::ofstream(config) << "perception:\n  map: kept\n";
  start(188, {"--config", config.string()});
  const auto stages = [](const formats::Result& r) {
    std::set<std::string> out;
    for (const auto& [stage, ms] : r.timings_ms) out.insert(stage);
    return out;
  };
  formats::DepthRequest request = make_request(named_scene("box"), {});
  request.stream_id = "head";
  for (int i = 0; i < 2; ++i) {
    auto r = client().request(request, 30s);
    ASSERT_TRUE(r) << r.error();
    ASSERT_TRUE(r->ok) << r->message;
    EXPECT_FALSE(r->grasps.empty());
    EXPECT_TRUE(stages(*r).count("scene_map")) << "frame " << i << " was not planned in its stream's map";
  }
  formats::DepthRequest alone = request;
  alone.stream_id = "";
  auto r = client().request(alone, 30s);
  ASSERT_TRUE(r && r->ok);
  EXPECT_FALSE(stages(*r).count("scene_map")) << "a frame without a stream has a map of its own";
  formats::DepthRequest moved = request;
  moved.camera.T_base_camera.translation().x() += 1.0;  // the base drove off without a clear
  r = client().request(moved, 30s);
  ASSERT_TRUE(r && r->ok) << (r ? r->message : r.error());
  EXPECT_FALSE(stages(*r).count("scene_map")) << "a camera 1 m from the last one is not fused";
}

// One pipeline: graspd's three workers over DDS answer a frame exactly as the in-process pipeline
// of graspd-bench --in-process does (the same stage code, the same default configuration).
TEST_F(Service, AnswersExactlyAsTheInProcessPipeline) {
  start(125);
  for (const char* scene : {"box", "cylinder"}) {
    const formats::DepthRequest req = make_request(named_scene(scene), {});
    auto live = client().request(req, 20s);
    ASSERT_TRUE(live) << live.error();
    ASSERT_TRUE(live->ok) << live->message;
    bench::Pipeline pipeline{Config{}};
    auto local = pipeline.answer(req);
    ASSERT_TRUE(local) << local.error();
    ASSERT_EQ(live->grasps.size(), local->grasps.size()) << scene;
    ASSERT_FALSE(live->grasps.empty()) << scene;
    for (size_t i = 0; i < live->grasps.size(); ++i) {
      const auto &a = live->grasps[i], &b = local->grasps[i];
      EXPECT_LT((a.T_base_grasp.matrix() - b.T_base_grasp.matrix()).norm(), 1e-6) << scene << " grasp " << i;
      EXPECT_NEAR(a.width, b.width, 1e-9);
      EXPECT_NEAR(a.confidence, b.confidence, 1e-9);
      EXPECT_EQ(a.u, b.u);
      EXPECT_EQ(a.v, b.v);
      EXPECT_EQ(a.collision_free, b.collision_free);
    }
  }
}

TEST_F(Service, StandingCylinderClosesThroughItsAxis) {
  start(102);
  auto result = client().request(make_request(named_scene("cylinder"), {}), 20s);
  ASSERT_TRUE(result) << result.error();
  ASSERT_TRUE(result->ok) << result->message;
  ASSERT_FALSE(result->grasps.empty());
  const auto& best = result->grasps.front();
  const Eigen::Vector3d c = best.contact_base, n = best.T_base_grasp.linear().col(0).cross(Eigen::Vector3d::UnitZ());
  EXPECT_LT(std::abs(c.dot(n.normalized())), 0.015);
}

// Nothing on a box wider than the gripper opens, nor on the table: from GP-net+ (the default) and
// from the analytic proposer.
TEST_F(Service, BoxWiderThanTheGripperGetsNoGraspAndNorDoesTheTable) {
  start(103);
  auto result = client().request(make_request(named_scene("wide-box"), {}), 20s);
  ASSERT_TRUE(result) << result.error();
  ASSERT_TRUE(result->ok) << result->message;
  EXPECT_TRUE(result->grasps.empty()) << result->grasps.size() << " from GP-net+";
}

TEST_F(Service, BoxWiderThanTheGripperGetsNoAnalyticGraspAndNorDoesTheTable) {
  const auto dir = testing::scratch_dir();
  std::ofstream((dir / "analytic.yaml").string()) << "inference:\n  proposer: analytic\n";
  start(194, {"--config", (dir / "analytic.yaml").string()});
  auto result = client().request(make_request(named_scene("wide-box"), {}), 20s);
  ASSERT_TRUE(result) << result.error();
  ASSERT_TRUE(result->ok) << result->message;
  EXPECT_TRUE(result->grasps.empty());
}

TEST_F(Service, TargetBoxKeepsOnlyGraspsWhoseContactIsInside) {
  start(111);
  testing::Rendering r;
  formats::DepthRequest req = make_request(named_scene("box"), {}, &r);
  const cv::Rect box = cv::boundingRect(r.mask == 2);
  req.target_box = box;
  auto on_target = client().request(req, 20s);
  ASSERT_TRUE(on_target) << on_target.error();
  ASSERT_TRUE(on_target->ok) << on_target->message;
  ASSERT_FALSE(on_target->grasps.empty());
  for (const auto& g : on_target->grasps) EXPECT_TRUE(box.contains(cv::Point(g.u, g.v)));
  req.target_box = cv::Rect(0, 400, 100, 80);  // table only
  auto off_target = client().request(req, 20s);
  ASSERT_TRUE(off_target) << off_target.error();
  ASSERT_TRUE(off_target->ok) << off_target->message;
  EXPECT_TRUE(off_target->grasps.empty());
}

/// Publishes a hand-made wire frame, to send what the client library would never build.
class RawSender {
 public:
  explicit RawSender(uint32_t domain)
      : participant_(domain, Config{}.dds_xml()), topic_(participant_, topics::kDepthFrame),
        writer_(participant_, topic_, dds::Qos::Reliable) {
    for (int i = 0; i < 200 && writer_.matched() == 0; ++i) std::this_thread::sleep_for(10ms);
  }
  void send(graspd_v1_DepthFrame& f) { writer_.write(f); }

 private:
  dds::Participant participant_;
  dds::Topic<graspd_v1_DepthFrame> topic_;
  dds::Writer<graspd_v1_DepthFrame> writer_;
};

TEST_F(Service, EveryMalformedFrameGetsAnErrorAndTheNextGoodFrameIsServed) {
  start(104);
  const formats::DepthRequest good = make_request(named_scene("box"), {});
  struct Case {
    std::string name, expected;
    std::function<void(formats::DepthRequest&)> spoil;
  };
  const std::vector<Case> cases = {
      {"camera size mismatch", "camera model is", [](auto& r) { r.camera.width = 320; }},
      {"zero focal length", "focal lengths", [](auto& r) { r.camera.k[0] = 0; }},
      {"negative focal length", "focal lengths", [](auto& r) { r.camera.k[4] = -500; }},
      {"NaN in K", "NaN", [](auto& r) { r.camera.k[2] = NAN; }},
      {"pose not rigid", "not a rigid transform", [](auto& r) { r.camera.T_base_camera.linear() *= 1.5; }},
      {"NaN in pose", "not a rigid transform", [](auto& r) { r.camera.T_base_camera.translation().x() = NAN; }},
      {"no valid depth", "no valid reading", [](auto& r) { r.depth.setTo(0); }},
      {"depth out of range", "no depth reading within", [](auto& r) { r.depth.setTo(5000); }},
      {"unknown encoding", "unknown encoding", [](auto& r) { r.depth = cv::Mat1b(r.depth.rows, r.depth.cols, uchar(7)); }},
      {"zero size", "zero size", [](auto& r) { r.depth = cv::Mat1w(); r.camera.width = r.camera.height = 0; }},
      {"absurd dimensions", "outside the accepted range", [](auto& r) {
         r.depth = cv::Mat1w(2, 20000, uint16_t(600)); r.camera.width = 20000; r.camera.height = 2; }},
      {"target box outside", "target box", [](auto& r) { r.target_box = cv::Rect(600, 400, 100, 100); }},
  };
  for (const auto& c : cases) {
    formats::DepthRequest bad = good;
    bad.depth = good.depth.clone();
    c.spoil(bad);
    auto result = client().request(bad, 20s);
    ASSERT_TRUE(result) << c.name << ": " << result.error();
    EXPECT_FALSE(result->ok) << c.name;
    EXPECT_EQ(result->status, "invalid_frame") << c.name;
    EXPECT_NE(result->message.find(c.expected), std::string::npos) << c.name << ": " << result->message;
  }

  // What the client library never sends: wrong data length, wrong step, big-endian data.
  RawSender raw(domain());
  std::vector<uint8_t> data(640 * 480 * 2, 0x58);
  const std::string encoding = "16UC1", empty;
  const auto raw_frame = [&](uint64_t id) {
    graspd_v1_DepthFrame f{};
    f.request_id = id;
    f.header.frame_id = wire::lend(empty);
    f.stream_id = wire::lend(empty);
    f.camera.width = 640;
    f.camera.height = 480;
    const double k[9] = {620, 0, 320, 0, 620, 240, 0, 0, 1};
    std::copy(k, k + 9, f.camera.k);
    f.camera.distortion_model = wire::lend(empty);
    const double T[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    std::copy(T, T + 16, f.T_base_camera);
    f.width = 640;
    f.height = 480;
    f.encoding = wire::lend(encoding);
    f.step = 1280;
    wire::lend(f.data, data);
    return f;
  };
  struct RawCase {
    uint64_t id;
    std::string expected;
    std::function<void(graspd_v1_DepthFrame&)> spoil;
  };
  std::vector<uint8_t> short_data(1000, 1);
  const std::vector<RawCase> raw_cases = {
      {0xfeed0001, "data has", [&](auto& f) { wire::lend(f.data, short_data); }},
      {0xfeed0002, "step", [](auto& f) { f.step = 640; }},
      {0xfeed0003, "big-endian", [](auto& f) { f.is_bigendian = 1; }},
  };
  for (const auto& c : raw_cases) {
    graspd_v1_DepthFrame f = raw_frame(c.id);
    c.spoil(f);
    raw.send(f);
  }
  // The client only claims results of its own ids; watch for these instead.
  std::map<uint64_t, formats::Result> seen;
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  client().watch(
      [&](const formats::Result& r) {
        if ((r.request_id >> 16) == 0xfeed) seen[r.request_id] = r;
        return seen.size() < raw_cases.size();
      },
      [&] { return std::chrono::steady_clock::now() > deadline; });
  for (const auto& c : raw_cases) {
    ASSERT_TRUE(seen.count(c.id)) << c.expected;
    EXPECT_EQ(seen[c.id].status, "invalid_frame");
    EXPECT_NE(seen[c.id].message.find(c.expected), std::string::npos) << seen[c.id].message;
  }

  auto result = client().request(good, 20s);
  ASSERT_TRUE(result) << result.error();
  EXPECT_TRUE(result->ok) << result->message;
  EXPECT_FALSE(result->grasps.empty());
  auto status = client().status(5s, true);
  ASSERT_TRUE(status) << status.error();
  EXPECT_GE(status->results_error, cases.size() + raw_cases.size());
}

class WorkerDeath : public DaemonTest, public ::testing::WithParamInterface<std::pair<std::string, uint32_t>> {};

TEST_P(WorkerDeath, KilledWorkerIsRestartedItsRequestAnsweredAndTheNextServed) {
  const auto& [worker, domain_id] = GetParam();
  start(domain_id);
  const int pid = worker_pid(worker);
  ASSERT_GT(pid, 0);
  const formats::DepthRequest req = make_request(named_scene("box"), {});
  const uint64_t id = client().send(req);
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  auto lost = client().wait_result(id, 20s);
  ASSERT_TRUE(lost) << lost.error();
  EXPECT_FALSE(lost->ok);
  EXPECT_TRUE(lost->status == "worker_failed" || lost->status == "unavailable") << lost->status;
  EXPECT_NE(lost->message.find(worker), std::string::npos) << lost->message;

  auto ready = client().wait_ready(30s);
  ASSERT_TRUE(ready) << ready.error();
  bool restarted = false;
  for (const auto& w : ready->workers) {
    if (w.name != worker) continue;
    EXPECT_NE(w.pid, pid);
    EXPECT_EQ(w.restarts, 1u);
    restarted = true;
  }
  EXPECT_TRUE(restarted);
  auto next = client().request(req, 20s);
  ASSERT_TRUE(next) << next.error();
  EXPECT_TRUE(next->ok) << next->message;
}

INSTANTIATE_TEST_SUITE_P(EachWorker, WorkerDeath,
                         ::testing::Values(std::pair<std::string, uint32_t>{"perception", 105},
                                           std::pair<std::string, uint32_t>{"inference", 106},
                                           std::pair<std::string, uint32_t>{"planner", 107}),
                         [](const auto& param_info) { return param_info.param.first; });

/// What a process's descriptors above stderr refer to ("socket:[4711]", "pipe:[12]", a path).
std::set<std::string> descriptor_targets(int pid) {
  std::set<std::string> targets;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/fd", ec)) {
    if (std::stoi(e.path().filename().string()) <= 2) continue;
    const auto target = std::filesystem::read_symlink(e.path(), ec);
    if (!ec) targets.insert(target.string());
  }
  return targets;
}

// Workers are started with stdin, stdout and stderr only: none holds one of the daemon's DDS
// sockets (or any other socket or pipe of the daemon's).
TEST_F(Service, WorkersHoldNoDescriptorOfTheDaemons) {
  start(124);
  const auto daemon_targets = descriptor_targets(daemon().pid());
  size_t daemon_sockets = 0;
  for (const auto& t : daemon_targets) daemon_sockets += t.rfind("socket:", 0) == 0;
  ASSERT_GT(daemon_sockets, 0u) << "graspd holds no socket: is /proc readable?";
  for (const char* w : {"perception", "inference", "planner"}) {
    const int pid = worker_pid(w);
    ASSERT_GT(pid, 0) << w;
    for (const auto& t : descriptor_targets(pid)) {
      if (t.rfind("socket:", 0) != 0 && t.rfind("pipe:", 0) != 0) continue;
      EXPECT_EQ(daemon_targets.count(t), 0u) << "worker " << w << " holds the daemon's " << t;
    }
  }
}

/// A client that stops reading: `graspctl watch` (a reader of every result), SIGSTOPped once it
/// has printed a result, so its DDS threads stop acknowledging. Its participant's lease (300 s in
/// the test's Cyclone XML) keeps graspd from dropping it while the test runs, however slowly frames
/// are served (under ASan on a slow machine a frame takes 2 s).
class StoppedClient {
 public:
  StoppedClient(uint32_t domain, const std::string& cyclone_xml, const std::string& out)
      : out_(out),
        process_("/bin/sh", {"-c", "exec env CYCLONEDDS_URI=file://" + cyclone_xml + " " + bin_dir() +
                                       "/graspctl watch --json --domain " + std::to_string(domain) + " > " + out}) {}
  ~StoppedClient() { process_.signal(SIGCONT); }
  bool printed_something() const { return std::filesystem::exists(out_) && std::filesystem::file_size(out_) > 0; }
  void stop() { process_.signal(SIGSTOP); }
  void resume() { process_.signal(SIGCONT); }

 private:
  std::string out_;
  service::ChildProcess process_;
};

/// The tuned loopback XML with a 16 kB writer history limit (a result of 10 grasps is ~2.1 kB, so a
/// stopped reader fills it after ~8 results, and a KEEP_LAST history of 4 never does) and a 300 s
/// lease; graspd (dds.config_file) and the stopped client both use it.
std::string write_test_dds_config(const std::filesystem::path& dir, int result_history) {
  std::ifstream in(std::string(GRASPD_SOURCE_DIR) + "/deploy/cyclonedds.xml");
  std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto replace = [&](const std::string& from, const std::string& to) {
    const auto at = xml.find(from);
    if (at != std::string::npos) xml.replace(at, from.size(), to);
    return at != std::string::npos;
  };
  EXPECT_TRUE(replace("<LeaseDuration>3s</LeaseDuration>", "<LeaseDuration>300s</LeaseDuration>"));
  EXPECT_TRUE(replace("<WhcHigh>4MiB</WhcHigh>", "<WhcHigh>16kB</WhcHigh>"));
  EXPECT_TRUE(replace("<WhcHighInit>4MiB</WhcHighInit>", "<WhcHighInit>16kB</WhcHighInit>"));
  std::ofstream((dir / "cyclonedds.xml").string()) << xml;
  std::ofstream((dir / "graspd.yaml").string()) << "dds:\n  config_file: " << (dir / "cyclonedds.xml").string()
                                                 << "\nservice:\n  result_history: " << result_history << "\n";
  return (dir / "graspd.yaml").string();
}

// One client stopped while another streams frames: with the default KEEP_LAST result history the
// stopped client loses its oldest results, and every frame of the other is answered; graspd never
// blocks on it and counts no failed write.
class Delivery : public DaemonTest {
 protected:
  /// Starts graspd with the test's DDS configuration and `result_history`, and a client that is
  /// stopped once it has read a result of ours.
  void start_and_stop_a_client(uint32_t domain, int result_history) {
    const auto dir = testing::scratch_dir();
    start(domain, {"--config", write_test_dds_config(dir, result_history)});
    stopped_ = std::make_unique<StoppedClient>(domain, (dir / "cyclonedds.xml").string(), (dir / "watch.json").string());
    ASSERT_TRUE(eventually([&] {
      auto r = client().request(req_, 20s);
      return r && r->ok && stopped_->printed_something();
    }));
    stopped_->stop();
  }
  const formats::DepthRequest req_ = make_request(named_scene("box"), {});
  std::unique_ptr<StoppedClient> stopped_;
};

TEST_F(Delivery, StoppedClientDoesNotBlockTheOthers) {
  start_and_stop_a_client(127, 4);
  const formats::DepthRequest& req = req_;
  for (int i = 0; i < 60; ++i) {
    auto r = client().request(req, 10s);
    ASSERT_TRUE(r) << "frame " << i << ": " << r.error();
    ASSERT_TRUE(r->ok) << "frame " << i << ": " << r->message;
  }
  EXPECT_FALSE(daemon().poll()) << "graspd ended";
  auto s = client().status(5s, true);
  ASSERT_TRUE(s) << s.error();
  ASSERT_TRUE(s->delivery);
  EXPECT_EQ(s->delivery->write_errors, 0u) << s->delivery->last_error;
}

// With service.result_history 0 (KEEP_ALL) a stopped client blocks each result write for 1 s until
// it fails: graspd logs and counts every failed write, stays up and keeps serving, and is back to
// normal once the client reads again. (Before, the first failed write ended the daemon.)
TEST_F(Delivery, FailedResultWritesAreCountedAndGraspdKeepsServing) {
  start_and_stop_a_client(128, 0);
  const formats::DepthRequest& req = req_;
  bool counted = false;
  for (int i = 0; i < 120 && !counted; ++i) {
    client().wait_result(client().send(req), 3s);  // answers may be lost now: that is the point
    auto s = client().status(5s, true);
    ASSERT_TRUE(s) << s.error();
    counted = s->delivery && s->delivery->write_errors > 0 && s->delivery->results_undelivered > 0;
  }
  ASSERT_TRUE(counted) << "no failed write after 120 frames";
  EXPECT_FALSE(daemon().poll()) << "graspd ended on a failed write";
  auto s = client().status(5s, true);
  ASSERT_TRUE(s) << s.error();
  EXPECT_TRUE(s->ready);
  // The stopped client is graspd's client library, which reads the v3 results.
  EXPECT_NE(s->delivery->last_error.find(topics::kGraspResultV3), std::string::npos) << s->delivery->last_error;

  stopped_->resume();
  ASSERT_TRUE(eventually([&] {
    auto r = client().request(req, 10s);
    return r && r->ok;
  })) << "graspd did not serve again after the client resumed";
}

// The default configuration is GP-net+ with the model that ships in models/: a grasp on the box
// through the live service, and the status names the proposer and the model.
TEST_F(Service, GpnetProposesAGraspOnABoxWithTheShippedModelAndTheStatusNamesIt) {
  start(140);
  auto result = client().request(make_request(named_scene("box"), {}), 20s);
  ASSERT_TRUE(result) << result.error();
  ASSERT_TRUE(result->ok) << result->message;
  ASSERT_FALSE(result->grasps.empty());
  EXPECT_TRUE(result->grasps.front().collision_free);
  // Its contact is on the box (5 x 7 x 10 cm at the table centre), not on the table.
  EXPECT_GT(result->grasps.front().contact_base.z(), 0.005);
  EXPECT_LT(result->grasps.front().contact_base.head<2>().norm(), 0.07);
  auto s = client().status(5s, true);
  ASSERT_TRUE(s) << s.error();
  EXPECT_EQ(s->proposer, "gpnet");
  EXPECT_EQ(s->model.rfind("gpnet.onnx fnv1a64:", 0), 0u) << s->model;
}

// With planner.arm.enabled the robot's arm is planned for the best grasps: the plans come with the
// result (graspd/v1/arm_plans), the grasps the arm reaches first, each with its three timed
// trajectories; the others say why not.
TEST_F(Service, TheArmsPlansComeWithTheGraspsReachableOnesFirst) {
  const auto config = testing::scratch_dir() / "arm.yaml";
  // Budgets that ask what is reachable, not how fast (bench/ measures that).
  std::ofstream(config) << "planner:\n  arm:\n    enabled: true\n    time_budget_s: 5\n    grasp_time_budget_s: 2\n";
  start(151, {"--config", config.string()});
  // The robot stands 0.65 m before the box (the table's edge is at 0.6 m), the table top 0.72 m
  // above its floor; its head camera looks at the box from its side of the table.
  formats::DepthRequest request = make_request(named_scene("box"), {0.6, 0.87, M_PI});
  const Eigen::Isometry3d T_base_world(Eigen::Translation3d(0.65, 0.0, 0.72));
  request.camera.T_base_camera = T_base_world * request.camera.T_base_camera;
  auto result = client().request(request, 30s);
  ASSERT_TRUE(result) << result.error();
  ASSERT_TRUE(result->ok) << result->message;
  ASSERT_FALSE(result->grasps.empty());
  ASSERT_TRUE(result->arm) << "no arm plans with the result";
  const formats::ArmPlans& arm = *result->arm;
  EXPECT_NE(arm.robot.find("tiago_like.yaml"), std::string::npos) << arm.robot;
  ASSERT_EQ(arm.joint_names.size(), 8u);
  EXPECT_EQ(arm.joint_names.front(), "torso_lift_joint");
  EXPECT_EQ(arm.start.size(), 8u);
  ASSERT_FALSE(arm.plans.empty());
  ASSERT_TRUE(arm.plans.front().reachable()) << arm.plans.front().status << ": " << arm.plans.front().reason;
  EXPECT_EQ(arm.plans.front().grasp, 0u) << "the reachable grasps are ranked first";
  // How each grasp's orientation was chosen comes with it (v3): the best was planned at least once,
  // and the grasp's pose is the orientation kept.
  ASSERT_EQ(result->choices.size(), result->grasps.size());
  EXPECT_GE(result->choices.front().tried, 1u);
  EXPECT_LE(std::abs(result->choices.front().turn), M_PI / 2 + 1e-9);
  bool seen_unreachable = false;
  for (const auto& plan : arm.plans) {
    ASSERT_LT(plan.grasp, result->grasps.size());
    if (!plan.reachable()) {
      seen_unreachable = true;
      EXPECT_FALSE(plan.reason.empty()) << plan.status;
      continue;
    }
    EXPECT_FALSE(seen_unreachable) << "a reachable grasp after an unreachable one";
    for (const auto* t : {&plan.to_pregrasp, &plan.approach, &plan.lift}) {
      ASSERT_GE(t->points.size(), 2u);
      EXPECT_EQ(t->joint_names, arm.joint_names);
      EXPECT_EQ(t->points.front().time, 0.0);
      EXPECT_GT(t->points.back().time, 0.0);
      for (double v : t->points.back().velocities) EXPECT_EQ(v, 0.0) << "at rest at the end";
      for (const auto& p : t->points) ASSERT_EQ(p.positions.size(), 8u);
    }
    EXPECT_EQ(plan.to_pregrasp.points.front().positions, arm.start);
    EXPECT_EQ(plan.to_pregrasp.points.back().positions, plan.approach.points.front().positions);
    EXPECT_EQ(plan.approach.points.back().positions, plan.lift.points.front().positions);
  }
  std::set<std::string> stages;
  for (const auto& [stage, ms] : result->timings_ms) stages.insert(stage);
  EXPECT_TRUE(stages.count("arm_planning"));

  // Planned from the robot's joint state when it sends one naming every joint of the group (in any
  // order, with others besides); from home when one is missing.
  std::vector<std::string> names(arm.joint_names.rbegin(), arm.joint_names.rend());
  std::vector<double> positions(arm.start.rbegin(), arm.start.rend());
  names.push_back("head_1_joint");
  positions.push_back(0.2);
  positions[names.size() - 2] = 0.30;  // the torso lift (first of the group), raised
  client().send_joint_state(names, positions);
  std::vector<double> expected = arm.start;
  expected[0] = 0.30;
  ASSERT_TRUE(eventually([&] {
    auto r = client().request(request, 30s);
    return r && r->ok && r->arm && r->arm->start == expected;
  })) << "the arm was not planned from the joint state sent";
  names.erase(names.begin());  // arm_7_joint missing
  positions.erase(positions.begin());
  client().send_joint_state(names, positions);
  ASSERT_TRUE(eventually([&] {
    auto r = client().request(request, 30s);
    return r && r->ok && r->arm && r->arm->start == arm.start;
  })) << "an incomplete joint state was used";
  EXPECT_THROW(client().send_joint_state({"a", "b"}, {0.1}), std::invalid_argument);
}

// A model file that is not one: graspd stops at start-up with the reason, before any worker runs.
TEST(GpnetModelFile, ABrokenModelStopsGraspdAtStartWithTheReason) {
  const auto dir = testing::scratch_dir();
  std::ofstream((dir / "broken.onnx").string()) << "not a model";
  std::ofstream((dir / "broken.yaml").string()) << "inference:\n  proposer: gpnet\n  gpnet:\n    model: "
                                                 << (dir / "broken.onnx").string() << "\n";
  const auto run = run_command("timeout 30 " + bin_dir() + "/graspd --domain 141 --config " +
                               (dir / "broken.yaml").string());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("is not an ONNX model"), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find("started"), std::string::npos) << "a worker was started:\n" << run.err;
}

TEST_F(Service, SigtermStopsGraspdAndLeavesNoWorkerRunning) {
  start(108);
  std::vector<int> pids;
  for (const char* w : {"perception", "inference", "planner"}) pids.push_back(worker_pid(w));
  for (int pid : pids) ASSERT_GT(pid, 0);
  daemon().signal(SIGTERM);
  std::optional<std::string> exit;
  for (int i = 0; i < 1000 && !exit; ++i) {
    exit = daemon().poll();
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_TRUE(exit) << "graspd did not exit within 10 s of SIGTERM";
  EXPECT_EQ(*exit, "exited with 0");
  for (int pid : pids) EXPECT_TRUE(kill(pid, 0) == -1 && errno == ESRCH) << "worker " << pid << " still running";
}

}  // namespace
}  // namespace graspd::integration
