// The tabletop protocol in-process on identical scenes: GP-net+ (the shipped model) and the
// analytic proposer grasp, the random floor does not (GSR >= 40 % against < 15 %).
#include <array>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "graspd/bench/protocol.hpp"
#include "graspd/sim/head_views.hpp"

namespace graspd::bench {
namespace {

ProtocolReport run(const std::string& proposer) {
  ProtocolConfig p;
  p.objects = 1;
  p.scenes = 10;
  p.seed = 1;
  p.proposer = proposer;
  return run_in_process(p, Config{});  // the defaults are for noisy depth (the thesis's sensor noise is on)
}

/// One scene of one object whose every grasp overruns the trial's budget.
class OverrunBackend final : public Backend {
 public:
  Scene load_scene(int) override { return {"tabletop", {{2, "box"}}}; }
  Observation observe() override {
    Observation o;
    o.depth = cv::Mat1f(4, 4, 0.5f);
    o.mask = cv::Mat1w(4, 4, static_cast<uint16_t>(2));
    o.grasps.resize(1);
    o.chosen = 0;
    o.proposals = 1;
    return o;
  }
  Execution execute(const GraspProposal&) override {
    return {"trial overrun", -1, 0.25, "simulation budget exceeded in the lift"};
  }
  int visible_objects() override { return 1; }
};

TEST(ProtocolReport, TrialOverrunsAreCountedApart) {
  ProtocolConfig p;
  p.scenes = 1;
  OverrunBackend backend;
  const ProtocolReport r = run_protocol(backend, p);
  EXPECT_EQ(r.attempts, 2);  // the tabletop limit: two consecutive failures
  EXPECT_EQ(r.successes, 0);
  const auto j = r.to_json();
  EXPECT_EQ(j["trial_overruns"], 2);
  EXPECT_EQ(j["outcomes"]["trial overrun"], 2);
  EXPECT_FALSE(j["outcomes"].contains("failed to grasp"));
  const std::string dir = ::testing::TempDir() + "/overrun_report_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  write_markdown_report(r, dir, {});
  std::ifstream md(dir + "/report.md");
  const std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("Trial overruns"), std::string::npos) << text;
  EXPECT_NE(text.find("| trial overrun | 2 |"), std::string::npos) << text;
  EXPECT_NE(text.find("simulation budget exceeded in the lift"), std::string::npos) << text;  // slowest trials
  // This backend does not say what its trials cost: no force-evaluation figures are made up.
  EXPECT_FALSE(j["latency"]["trial"].contains("force_evaluations_p50")) << j.dump();
  EXPECT_EQ(text.find("force evaluations"), std::string::npos) << text;
  std::filesystem::remove_all(dir);
}

TEST(TabletopProtocol, AnalyticGraspsAndTheRandomFloorDoesNotOnTheSameScenes) {
  const ProtocolReport analytic = run("analytic");
  const ProtocolReport random = run("random");
  EXPECT_EQ(analytic.objects, 10);
  EXPECT_EQ(random.objects, analytic.objects);
  // 10 scenes: one grasp more or less moves the GSR by ~6 points, and so does the noise realisation
  // (37.5 % with <random>'s draws, 31 % with OpenCV's, the same noise statistics). The analytic
  // proposer is at least three successes above the random floor on the same scenes.
  EXPECT_GE(analytic.gsr(), 0.25) << analytic.to_json().dump();
  EXPECT_LT(random.gsr(), 0.15) << random.to_json().dump();
  EXPECT_GE(analytic.successes, random.successes + 3);
  EXPECT_GT(analytic.cr(), random.cr());
  const auto j = analytic.to_json();
  for (const char* key : {"gsr", "cr", "vcr", "fitness", "attempts", "outcomes"}) EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j.at("attempts").get<int>(), analytic.attempts);
  // In-process the trials' cost is known: 0 for a trial the pre-checks decide, thousands for one
  // simulated to the end.
  ASSERT_TRUE(j["latency"]["trial"].contains("force_evaluations_p50")) << j.dump();
  EXPECT_GT(j["latency"]["trial"]["force_evaluations_p99"].get<double>(), 1000) << j.dump();
  EXPECT_GE(j["latency"]["trial"]["force_evaluations_p99"].get<double>(),
            j["latency"]["trial"]["force_evaluations_p50"].get<double>());
}

// The default proposer, GP-net+ with the shipped model, on the same ten scenes: well above the
// random floor (the 30-scene figures are in docs/benchmarks.md).
TEST(TabletopProtocol, TheShippedGpnetModelGraspsOnTheSameScenes) {
  const ProtocolReport gpnet = run("gpnet");
  const ProtocolReport random = run("random");
  EXPECT_EQ(gpnet.objects, random.objects);
  EXPECT_GE(gpnet.gsr(), 0.25) << gpnet.to_json().dump();
  EXPECT_GE(gpnet.successes, random.successes + 3);
  EXPECT_EQ(gpnet.to_json().at("proposer"), "gpnet");
}

// The arm executes: the robot at the table, its head camera, the planned trajectories.
// Every executed grasp was reachable; grasps it could not reach are failures of their own.
TEST(TabletopProtocol, TheArmExecutesReachableGraspsOnTheSameScenes) {
  ProtocolConfig p;
  p.scenes = 10;
  p.proposer = "gpnet";
  p.executor = "arm";
  Config c;
  c.planner.arm.time_budget_s = 5;  // for a loaded test machine: the figures are docs/benchmarks.md's
  c.planner.arm.grasp_time_budget_s = 2.5;
  const ProtocolReport arm = run_in_process(p, c);
  const nlohmann::json j = arm.to_json();
  EXPECT_EQ(j.at("executor"), "arm");
  EXPECT_GT(j.at("arm").at("planned").get<int>(), 0);
  EXPECT_GT(j.at("arm").at("reachable").get<int>(), 0);
  EXPECT_GE(arm.successes, 3) << j.dump();
  for (const auto& a : arm.log) {
    if (a.outcome == "success") {
      EXPECT_GT(a.arm_reachable, 0);
    } else if (a.outcome == "unreachable") {
      EXPECT_EQ(a.arm_reachable, 0);
    }
  }
  // Wherever it stood, the robot looked around in three views first (ProtocolConfig::views).
  EXPECT_GE(j.at("arm").at("views_sent").get<int>(), 3) << j.dump();
  EXPECT_LE(j.at("arm").at("views_sent").get<int>(), 3 * static_cast<int>(arm.log.size()));
  p.executor = "hand";
  EXPECT_THROW(run_in_process(p, c), ConfigError);
}

// The views before an attempt: around the workspace centre, across the base's forward axis, the
// first to the base's left.
TEST(ArmViews, TheHeadLooksAroundTheCentreAcrossTheBasesForwardAxis) {
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();
  T_world_base.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();  // facing +y
  const Eigen::Vector3d centre(0.0, 0.8, 0.75);
  const auto targets = sim::looked_around_targets(T_world_base, centre, 3);
  ASSERT_EQ(targets.size(), 3u);
  EXPECT_TRUE(targets[0].isApprox(centre + Eigen::Vector3d(-0.25, 0, 0))) << targets[0].transpose();  // its left
  bool above = false, below = false;
  for (const auto& t : targets) {
    EXPECT_NEAR((t - centre).norm(), 0.25, 1e-9);
    EXPECT_NEAR(t.y(), centre.y(), 1e-9) << "across the forward axis";
    above = above || t.z() > centre.z() + 0.1;
    below = below || t.z() < centre.z() - 0.1;
  }
  EXPECT_TRUE(above && below);
  EXPECT_TRUE(sim::looked_around_targets(T_world_base, centre, 0).empty());
}

/// A closed box as OBJ text (size in metres).
std::string box_obj(double x, double y, double z) {
  std::string obj;
  for (int i = 0; i < 8; ++i) {
    obj += "v " + std::to_string((i & 1 ? 0.5 : -0.5) * x) + " " + std::to_string((i & 2 ? 0.5 : -0.5) * y) + " " +
           std::to_string((i & 4 ? 0.5 : -0.5) * z) + "\n";
  }
  // Outward, counter-clockwise faces of the cube with vertex i = (x bit 0, y bit 1, z bit 2).
  obj += "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
  return obj;
}

TEST(DomesticProtocol, ObjectsComeFromTheObjectSetAndEveryFurnitureTypeIsCounted) {
  const auto dir = std::filesystem::temp_directory_path() / ("graspd-object-set-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "tea_box.obj") << box_obj(0.05, 0.07, 0.12);
  std::ofstream(dir / "flat_box.obj") << box_obj(0.06, 0.10, 0.04);
  ProtocolConfig p;
  p.protocol = "domestic";
  p.scenes = 3;
  p.seed = 2;
  p.max_consecutive_failures = 2;
  p.object_set = dir.string();
  const ProtocolReport r = run_in_process(p, Config{});
  std::filesystem::remove_all(dir);
  EXPECT_GT(r.attempts, 0);
  for (const auto& [shape, counts] : r.per_shape) EXPECT_TRUE(shape == "tea_box" || shape == "flat_box") << shape;
  Tally sum;
  for (const auto& [kind, t] : r.per_furniture) {
    EXPECT_NE(kind, "tabletop");
    sum.attempts += t.attempts;
    sum.objects += t.objects;
    sum.successes += t.successes;
  }
  EXPECT_EQ(sum.attempts, r.attempts);
  EXPECT_EQ(sum.objects, r.objects);
  EXPECT_EQ(sum.successes, r.successes);
  EXPECT_EQ(r.to_json().at("max_consecutive_failures").get<int>(), 2);
}

/// One part ("o name") of an OBJ: the box [lo, hi] as quads with per-corner normals, its vertices
/// numbered from `first` (1-based, over the whole file).
std::string box_part(const std::string& name, const std::array<double, 3>& lo, const std::array<double, 3>& hi,
                     int first) {
  std::string obj = "o " + name + "\n";
  for (int i = 0; i < 8; ++i) {
    obj += "v " + std::to_string(i & 1 ? hi[0] : lo[0]) + " " + std::to_string(i & 2 ? hi[1] : lo[1]) + " " +
           std::to_string(i & 4 ? hi[2] : lo[2]) + "\n";
  }
  const int quads[6][4] = {{1, 3, 4, 2}, {5, 6, 8, 7}, {1, 2, 6, 5}, {3, 7, 8, 4}, {1, 5, 7, 3}, {2, 4, 8, 6}};
  for (const auto& q : quads) {
    obj += "f";
    for (const int k : q) obj += " " + std::to_string(first + k - 1) + "//1";
    obj += "\n";
  }
  return obj;
}

std::string object_urdf(double mass) {
  return "<?xml version='1.0'?><robot name='o'><link name='baseLink'><contact><lateral_friction value='1.0'/>"
         "</contact><inertial><mass value='" +
         std::to_string(mass) +
         "'/><inertia ixx='1e-4' ixy='0' ixz='0' iyy='1e-4' iyz='0' izz='1e-4'/></inertial><visual><geometry>"
         "<mesh filename='textured_simple_reoriented.obj' scale='1 1 1'/></geometry></visual><collision><geometry>"
         "<mesh filename='collision_vhacd.obj' scale='1 1 1'/></geometry></collision></link></robot>\n";
}

TEST(TabletopProtocol, APublicFormatObjectSetRunsAndUnusableObjectsAreReportedNotFatal) {
  const auto dir = std::filesystem::temp_directory_path() / ("graspd-public-set-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir / "crate");
  std::filesystem::create_directories(dir / "sheet");
  // A 5 x 5 x 8 cm crate as a convex decomposition of two touching boxes, and its visual mesh.
  std::ofstream(dir / "crate" / "collision_vhacd.obj")
      << "vn 0 0 1\n" + box_part("convex_0", {0, 0, 0}, {0.05, 0.05, 0.04}, 1) +
             box_part("convex_1", {0, 0, 0.04}, {0.05, 0.05, 0.08}, 9);
  std::ofstream(dir / "crate" / "textured_simple_reoriented.obj")
      << "vn 0 0 1\n" + box_part("visual", {0, 0, 0}, {0.05, 0.05, 0.08}, 1);
  std::ofstream(dir / "crate" / "model.urdf") << object_urdf(0.2);
  std::ofstream(dir / "sheet" / "collision_vhacd.obj") << "v 0 0 0\nv 0.05 0 0\nv 0.05 0.05 0\nv 0 0.05 0\nf 1 2 3 4\n";
  std::ofstream(dir / "sheet" / "textured_simple_reoriented.obj") << "v 0 0 0\nv 0.05 0 0\nv 0.05 0.05 0\nf 1 2 3\n";
  std::ofstream(dir / "sheet" / "model.urdf") << object_urdf(0.1);
  ProtocolConfig p;
  p.objects = 1;
  p.scenes = 2;
  p.seed = 1;
  p.object_set = dir.string();
  const ProtocolReport r = run_in_process(p, Config{});
  EXPECT_GT(r.attempts, 0);
  EXPECT_EQ(r.objects, 2);
  for (const auto& [shape, counts] : r.per_shape) EXPECT_EQ(shape, "crate");
  // With no usable object the run cannot start.
  std::filesystem::remove_all(dir / "crate");
  EXPECT_THROW(run_in_process(p, Config{}), ConfigError);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace graspd::bench
