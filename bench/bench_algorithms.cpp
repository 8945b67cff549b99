// Micro-benchmarks of the algorithms on one 640x480 frame of the box scene (Google Benchmark).
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <benchmark/benchmark.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/dnn.hpp>

#include <octomap/OcTree.h>

#include "graspd/bench/pipeline.hpp"
#include "graspd/common/geometry.hpp"
#include "graspd/common/sight_lines.hpp"
#include "graspd/config/config.hpp"
#include "graspd/datagen/antipodal.hpp"
#include "graspd/datagen/dataset.hpp"
#include "graspd/datagen/hinge.hpp"
#include "graspd/datagen/image_labels.hpp"
#include "graspd/datagen/scene_labels.hpp"
#include "graspd/formats/files.hpp"
#include "graspd/inference/analytic_proposer.hpp"
#include "graspd/inference/gpnet_input.hpp"
#include "graspd/inference/gpnet_proposer.hpp"
#include "graspd/inference/inference_stage.hpp"
#include "graspd/perception/collision_map.hpp"
#include "graspd/perception/depth_frame.hpp"
#include "graspd/perception/perception_stage.hpp"
#include "graspd/planner/arm_robot.hpp"
#include "graspd/planner/grasp_checker.hpp"
#include "graspd/planner/planner_stage.hpp"
#include "graspd/planner/scene_map.hpp"
#include "graspd/planner/self_filter.hpp"
#include "graspd/sim/clearance.hpp"
#include "graspd/sim/depth_noise.hpp"
#include "graspd/sim/grasp_trial.hpp"
#include "graspd/sim/tabletop.hpp"
#include "graspd/testing/scenes.hpp"

namespace {

struct Frame {
  graspd::Config config;
  graspd::testing::Rendering rendering;
  graspd::formats::DepthRequest request;
  Frame() { request = graspd::testing::make_request(graspd::testing::named_scene("box"), {}, &rendering); }
};

const Frame& frame() {
  static const Frame f;
  return f;
}

void BM_SurfaceMaps(benchmark::State& state) {
  const auto& f = frame();
  const auto& a = f.config.inference.analytic;
  for (auto _ : state) {
    auto maps = graspd::inference::compute_surface_maps(f.rendering.depth, graspd::testing::thesis_camera(),
                                                        a.normal_radius_px, a.max_depth_jump);
    graspd::inference::label_convex_segments(maps, a.max_depth_jump, a.concavity_tolerance, a.min_width);
    benchmark::DoNotOptimize(maps.segments.data);
  }
}
BENCHMARK(BM_SurfaceMaps)->Unit(benchmark::kMillisecond);

void BM_AnalyticProposer(benchmark::State& state) {
  const auto& f = frame();
  graspd::Config config = f.config;
  config.inference.threads = static_cast<int>(state.range(0));
  graspd::inference::AnalyticProposer proposer(config.inference, config.gripper);
  graspd::inference::DepthInput in{f.rendering.depth, graspd::testing::thesis_camera(), {}};
  size_t n = 0;
  for (auto _ : state) n = proposer.propose(in).size();
  state.counters["proposals"] = static_cast<double>(n);
}
BENCHMARK(BM_AnalyticProposer)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

// The same frame as a camera driver sends it: 16UC1, quantised to millimetres.
void BM_AnalyticProposerMillimetres(benchmark::State& state) {
  const auto& f = frame();
  graspd::inference::AnalyticProposer proposer(f.config.inference, f.config.gripper);
  const cv::Mat1f depth = graspd::formats::depth_in_metres(f.request.depth, 0.001);
  graspd::inference::DepthInput in{depth, graspd::testing::thesis_camera(), {}};
  size_t n = 0;
  for (auto _ : state) n = proposer.propose(in).size();
  state.counters["proposals"] = static_cast<double>(n);
}
BENCHMARK(BM_AnalyticProposerMillimetres)->Unit(benchmark::kMillisecond);

// The inference stage as graspd-inference runs it, default configuration (GP-net+ with the shipped
// model: input, forward, decoding, NMS): the clean box frame
// against a noisy 5-object tabletop frame (the thesis's sensor noise, as graspd-sim render and the
// mock robot make it), in one run. The target: noisy no slower than 1.5x clean.
/// The noisy 5-object tabletop frame as a camera driver sends it (millimetres) with its camera.
const graspd::formats::DepthRequest& noisy_tabletop_request() {
  static const graspd::formats::DepthRequest request = [] {
    const auto scene = graspd::sim::make_tabletop_scene(5, 3);
    const auto T = graspd::sim::camera_on_sphere(scene.workspace_centre, 0.6, 60 * M_PI / 180, 0.5);
    const auto image = scene.ray_cast_scene().render(graspd::sim::thesis_camera(), T);
    graspd::formats::DepthRequest r;
    r.depth = graspd::formats::depth_to_millimetres(graspd::sim::add_depth_noise(image.depth, 620.3, {}, 3));
    r.camera = graspd::formats::camera_info(graspd::sim::thesis_camera(), T);
    return r;
  }();
  return request;
}

/// The same read back as perception does (metres).
const cv::Mat1f& noisy_tabletop_depth() {
  static const cv::Mat1f depth = graspd::formats::depth_in_metres(noisy_tabletop_request().depth, 0.001);
  return depth;
}

void BM_InferenceStage(benchmark::State& state) {
  const auto& f = frame();
  graspd::inference::InferenceStage stage(f.config.inference, f.config.gripper);
  const cv::Mat1f depth = state.range(0) == 0 ? graspd::formats::depth_in_metres(f.request.depth, 0.001)
                                              : noisy_tabletop_depth();
  size_t n = 0;
  for (auto _ : state) n = stage.propose(depth, graspd::sim::thesis_camera(), {}, Eigen::Isometry3d::Identity()).size();
  state.counters["proposals"] = static_cast<double>(n);
  state.SetLabel(state.range(0) == 0 ? "clean box frame" : "noisy 5-object tabletop frame");
}
BENCHMARK(BM_InferenceStage)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The analytic baseline's stage on the same noisy frame, for comparison with the default (GP-net+).
void BM_AnalyticInferenceStage(benchmark::State& state) {
  auto config = frame().config;
  config.inference.proposer = "analytic";
  graspd::inference::InferenceStage stage(config.inference, config.gripper);
  const cv::Mat1f depth = noisy_tabletop_depth();
  size_t n = 0;
  for (auto _ : state) n = stage.propose(depth, graspd::sim::thesis_camera(), {}, Eigen::Isometry3d::Identity()).size();
  state.counters["proposals"] = static_cast<double>(n);
  state.SetLabel("noisy 5-object tabletop frame");
}
BENCHMARK(BM_AnalyticInferenceStage)->Unit(benchmark::kMillisecond)->UseRealTime();

// The shipped GP-net+ network's forward pass alone (OpenCV DNN, inference.threads threads) on the
// prepared noisy 640x480 frame, up to its head (1/8 or 1/4 of the frame): no input preparation, upsampling,
// decoding or NMS (target: <= 20 ms).
void BM_GpnetForward(benchmark::State& state) {
  const auto config = frame().config;
  const auto info = graspd::inference::read_gpnet_model_info(graspd::inference::gpnet_model_path(config.inference));
  cv::setNumThreads(config.inference.threads);
  cv::dnn::Net net = cv::dnn::readNetFromONNX(info.path);
  net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  const cv::Mat1f& depth = noisy_tabletop_depth();
  cv::Mat blob(std::vector<int>{1, graspd::inference::kGpnetInputChannels, depth.rows, depth.cols}, CV_32F);
  graspd::inference::prepare_gpnet_input(depth, info.input, blob.ptr<float>());
  for (auto _ : state) {
    net.setInput(blob, "input");
    benchmark::DoNotOptimize(net.forward("head"));
  }
  state.SetLabel(std::to_string(depth.cols) + "x" + std::to_string(depth.rows) + ", " +
                 std::to_string(config.inference.threads) + " threads");
}
BENCHMARK(BM_GpnetForward)->Unit(benchmark::kMillisecond)->UseRealTime();

// A frame's collision map. Arg 0: at the default resolution; 1: at 1 cm (the default before
// 2026-12-25).
void BM_CollisionMap(benchmark::State& state) {
  const auto& f = frame();
  const double resolution = state.range(0) == 0 ? f.config.perception.octomap_resolution : 0.01;
  size_t voxels = 0;
  for (auto _ : state) {
    auto tree = graspd::perception::build_collision_map(f.rendering.depth, graspd::testing::thesis_camera(),
                                                        f.request.camera.T_base_camera, resolution,
                                                        f.config.perception.octomap_pixel_stride);
    voxels = tree->getNumLeafNodes();
    benchmark::DoNotOptimize(tree.get());
  }
  state.counters["voxels"] = static_cast<double>(voxels);
  state.SetLabel(std::to_string(static_cast<int>(std::lround(resolution * 1000))) + " mm");
}
BENCHMARK(BM_CollisionMap)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

/// The noisy 5-object tabletop frame as graspd-perception takes it off the wire.
graspd::perception::DepthFrameView noisy_tabletop_view() {
  const auto& request = noisy_tabletop_request();
  return graspd::bench::frame_view(request, request.depth);
}

// The perception stage as graspd-perception runs it on the noisy 5-object tabletop frame, default
// configuration, in its two steps: Arg 0, what inference waits for (validation, conversion,
// clipping: prepare_frame); 1, the collision map and the sight lines made beside inference
// (build_map). Arg 2 and 3: the same without sight lines (planner.unseen_space free).
void BM_PerceptionStage(benchmark::State& state) {
  const auto& config = frame().config;
  const bool sight = state.range(0) < 2;
  graspd::perception::PerceptionStage perception(config.perception, sight);
  const graspd::perception::DepthFrameView view = noisy_tabletop_view();
  for (auto _ : state) {
    auto prepared = perception.prepare_frame(view, "");
    if (!prepared) {
      state.SkipWithError(prepared.error().c_str());
      return;
    }
    if (state.range(0) % 2 == 1) {
      perception.build_map(*prepared);
      benchmark::DoNotOptimize(prepared->map.get());
    }
    benchmark::DoNotOptimize(prepared->frame.depth.data);
  }
  state.SetLabel(std::string(state.range(0) % 2 == 0 ? "prepare_frame" : "prepare_frame + build_map") +
                 (sight ? ", sight lines" : ", no sight lines"));
}
BENCHMARK(BM_PerceptionStage)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);

// The planner stage as graspd-planner runs it for the free gripper, default configuration: the
// noisy 5-object tabletop frame's proposals (GP-net+, the shipped model) checked against its
// collision map and its sight lines (planner.unseen_space prefer). Arg 0: no turns
// (planner.turn_step_deg 0); 1: the default turns; 2: the thesis's rule, unseen space free and no
// turns; 3: the default turns in a 1 cm map with no object tolerance beyond half a voxel diagonal
// (the defaults before 2026-12-25).
void BM_PlannerStage(benchmark::State& state) {
  graspd::Config config = frame().config;
  if (state.range(0) == 0 || state.range(0) == 2) config.planner.turn_step_deg = 0;
  if (state.range(0) == 2) config.planner.unseen_space = "free";
  if (state.range(0) == 3) {
    config.perception.octomap_resolution = 0.01;
    config.planner.object_tolerance = 0;
  }
  graspd::perception::PerceptionStage perception(config.perception, config.planner.reads_unseen_space());
  auto prepared = perception.prepare(noisy_tabletop_view(), "");
  if (!prepared) {
    state.SkipWithError(prepared.error().c_str());
    return;
  }
  graspd::inference::InferenceStage inference(config.inference, config.gripper);
  const auto candidates = inference.propose(prepared->frame.depth, prepared->frame.camera, prepared->frame.target,
                                            prepared->frame.T_base_camera);
  const graspd::planner::PlannerStage planner(config.gripper, config.planner);
  const graspd::planner::SeenSpace seen{&prepared->sight, nullptr};
  graspd::planner::Plan plan;
  for (auto _ : state) {
    plan = planner.plan(*prepared->map, candidates, nullptr, &seen);
    benchmark::DoNotOptimize(plan.grasps.data());
  }
  state.counters["candidates"] = static_cast<double>(candidates.size());
  state.counters["clear"] = static_cast<double>(plan.clear);
  state.counters["turned"] = static_cast<double>(plan.turned);
  const char* labels[] = {"no turns", "default turns", "unseen free, no turns", "default turns, 1 cm map"};
  state.SetLabel(labels[state.range(0)]);
}
BENCHMARK(BM_PlannerStage)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);

// Where a 640 x 480 frame saw through (perception keeps it for the planner's unseen-space rule).
// Arg: perception.sight_hole_fill_px (0: holes not filled; 8: the default), wide holes seen through.
void BM_SightLines(benchmark::State& state) {
  const auto& f = frame();
  const cv::Mat1f depth = f.rendering.depth.isContinuous() ? f.rendering.depth : f.rendering.depth.clone();
  const int fill_px = static_cast<int>(state.range(0));
  for (auto _ : state) {
    const graspd::SightLines sight(depth.ptr<float>(0), graspd::testing::thesis_camera(), f.request.camera.T_base_camera,
                                   graspd::perception::kSightBlock, fill_px, fill_px > 0);
    benchmark::DoNotOptimize(sight.nearest().data());
  }
}
BENCHMARK(BM_SightLines)->Arg(0)->Arg(8)->Unit(benchmark::kMillisecond);

// The planner's map of a frame: perception's occupied voxels ray-cast from the camera into a map
// with free and unknown space. Arg 0: a new map per frame (perception.map: frame); 1: the frame
// into its stream's map, which already holds it (perception.map: kept, a camera that stands still).
void BM_SceneMapInsert(benchmark::State& state) {
  const auto& f = frame();
  const auto occupied = graspd::perception::build_collision_map(
      f.rendering.depth, graspd::testing::thesis_camera(), f.request.camera.T_base_camera,
      f.config.perception.octomap_resolution, f.config.perception.octomap_pixel_stride);
  // As graspd-planner fuses a frame: its occupied voxels as the kept map's (planner.scene.resolution).
  const auto points =
      graspd::planner::voxel_centres(graspd::planner::occupied_centres(*occupied), f.config.planner.scene.resolution);
  const Eigen::Vector3d origin = f.request.camera.T_base_camera.translation();
  graspd::planner::SceneMap kept(f.config.planner.scene.resolution, f.config.planner.scene);
  kept.insert(points, origin);
  for (auto _ : state) {
    if (state.range(0) == 0) {
      graspd::planner::SceneMap map(f.config.planner.scene.resolution, f.config.planner.scene);
      benchmark::DoNotOptimize(map.insert(points, origin));
    } else {
      benchmark::DoNotOptimize(kept.insert(points, origin));
    }
  }
  state.SetLabel(std::to_string(points.size()) + " rays, " + std::to_string(kept.voxels()) + " leaves");
}
BENCHMARK(BM_SceneMapInsert)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The robot's own links cut out of a 640 x 480 frame's map (planner.scene.self_filter, the shipped
// robot at its home posture): every occupied voxel against each link shape's bounding sphere, and
// exactly against the shapes whose sphere holds it. Arg 0: the frame's table stands 0.75 m in front
// of the robot at 0.72 m, as the arm protocols place it; 1: where the frame has it, at the base
// frame's origin, inside the robot (the most the filter has to cut).
void BM_SelfFilter(benchmark::State& state) {
  const auto& f = frame();
  auto occupied = graspd::perception::build_collision_map(
      f.rendering.depth, graspd::testing::thesis_camera(), f.request.camera.T_base_camera,
      f.config.perception.octomap_resolution, f.config.perception.octomap_pixel_stride);
  if (state.range(0) == 0) {
    auto ahead = std::make_unique<octomap::OcTree>(occupied->getResolution());
    for (const auto& c : graspd::planner::occupied_centres(*occupied)) {
      ahead->updateNode(octomap::point3d(c.x() + 0.75f, c.y(), c.z() + 0.72f), true);
    }
    occupied = std::move(ahead);
  }
  const graspd::planner::ArmRobot arm = graspd::planner::load_arm_robot("");
  const graspd::planner::SelfFilter filter(arm.geometry, f.config.planner.scene.self_filter_padding);
  size_t cut = 0;
  for (auto _ : state) {
    state.PauseTiming();
    octomap::OcTree map(*occupied);
    state.ResumeTiming();
    cut = filter.cut(map, arm.robot.home).size();
  }
  state.SetLabel(std::to_string(graspd::planner::occupied_centres(*occupied).size()) + " voxels, " +
                 std::to_string(cut) + " on the robot");
}
BENCHMARK(BM_SelfFilter)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// A stream of one scene into its kept map: 600 noisy frames (20 s at 30 fps) of five objects on a
// table from one camera. Does the map grow with the frames, or with what was seen? Counters: the
// map's leaves after the first, the 100th and the last frame, and the median insert.
void BM_SceneMapStream(benchmark::State& state) {
  const graspd::Config config;
  const auto scene = graspd::sim::make_tabletop_scene(5, 1);
  const auto T = graspd::sim::camera_on_sphere(scene.workspace_centre, 0.6, 60 * M_PI / 180, 0.5);
  const auto image = scene.ray_cast_scene().render(graspd::sim::thesis_camera(), T);
  const int frames = static_cast<int>(state.range(0));
  for (auto _ : state) {
    graspd::planner::SceneMap map(config.planner.scene.resolution, config.planner.scene);
    std::vector<double> ms;
    for (int i = 0; i < frames; ++i) {
      cv::Mat1f depth = graspd::sim::add_depth_noise(image.depth, 620.3, {}, static_cast<uint64_t>(i) + 1);
      graspd::perception::clip_depth_range(depth, config.perception.min_depth, config.perception.max_depth);
      const auto occupied = graspd::perception::build_collision_map(depth, graspd::sim::thesis_camera(), T,
                                                                    config.perception.octomap_resolution,
                                                                    config.perception.octomap_pixel_stride);
      const auto fused = map.insert(
          graspd::planner::voxel_centres(graspd::planner::occupied_centres(*occupied), config.planner.scene.resolution),
          T.translation());
      if (fused) ms.push_back(fused->ms);
      if (i == 0) state.counters["leaves_1"] = static_cast<double>(map.voxels());
      if (i == 0) state.counters["tree_MB_1"] = static_cast<double>(map.tree().memoryUsage()) / 1e6;
      if (i == 99) state.counters["leaves_100"] = static_cast<double>(map.voxels());
    }
    state.counters["leaves_last"] = static_cast<double>(map.voxels());
    state.counters["tree_MB_last"] = static_cast<double>(map.tree().memoryUsage()) / 1e6;
    std::sort(ms.begin(), ms.end());
    state.counters["insert_p50_ms"] = ms.empty() ? 0 : ms[ms.size() / 2];
    state.counters["insert_p99_ms"] = ms.empty() ? 0 : ms[std::min(ms.size() - 1, ms.size() * 99 / 100)];
  }
}
BENCHMARK(BM_SceneMapStream)->Arg(600)->Unit(benchmark::kSecond)->Iterations(1);

// The simulated depth camera (target: <= 20 ms per 640x480 frame without noise).
void BM_RenderTabletop(benchmark::State& state) {
  const auto scene = graspd::sim::make_tabletop_scene(static_cast<int>(state.range(0)), 1);
  const auto rc = scene.ray_cast_scene();
  const auto T = graspd::sim::camera_on_sphere(scene.workspace_centre, 0.6, 60 * M_PI / 180, 0.5);
  for (auto _ : state) benchmark::DoNotOptimize(rc.render(graspd::sim::thesis_camera(), T).depth.data);
}
BENCHMARK(BM_RenderTabletop)->Arg(1)->Arg(5)->Unit(benchmark::kMillisecond);

void BM_DepthNoise(benchmark::State& state) {
  const auto scene = graspd::sim::make_tabletop_scene(5, 1);
  const auto T = graspd::sim::camera_on_sphere(scene.workspace_centre, 0.6, 60 * M_PI / 180, 0.5);
  const auto image = scene.ray_cast_scene().render(graspd::sim::thesis_camera(), T);
  uint64_t seed = 0;
  for (auto _ : state) benchmark::DoNotOptimize(graspd::sim::add_depth_noise(image.depth, 620.3, {}, ++seed).data);
}
BENCHMARK(BM_DepthNoise)->Unit(benchmark::kMillisecond);

// One physics grasp trial (target: <= 0.5 s per trial): the centred top-down grasp across
// a 5 x 5 x 10 cm box standing on the table, pre-checks and Simbody simulation included.
void BM_GraspTrial(benchmark::State& state) {
  auto scene = graspd::sim::make_tabletop_scene(0, 1);
  graspd::sim::SceneObject box;
  box.shape = "box";
  box.mesh = graspd::sim::make_box({0.05f, 0.05f, 0.10f});
  box.T_world_object.translation() = Eigen::Vector3f(static_cast<float>(scene.workspace_centre.x()),
                                                     static_cast<float>(scene.workspace_centre.y()),
                                                     static_cast<float>(scene.table_height) + 0.05f);
  box.id = 2;
  scene.objects.push_back(box);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = Eigen::Vector3d::UnitX();   // closing across the 5 cm faces
  T.linear().col(1) = -Eigen::Vector3d::UnitY();  // y = z x x
  T.linear().col(2) = -Eigen::Vector3d::UnitZ();  // top-down approach
  T.translation() = box.T_world_object.translation().cast<double>() + Eigen::Vector3d(0, 0, 0.025);
  const graspd::GripperConfig gripper;
  const graspd::sim::TrialConfig config;
  int successes = 0;
  for (auto _ : state) {
    const auto r = graspd::sim::run_grasp_trial(scene, T, 0.05, gripper, config);
    successes += r.outcome == graspd::sim::TrialOutcome::Success;
  }
  state.counters["success_rate"] = benchmark::Counter(successes, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_GraspTrial)->Unit(benchmark::kMillisecond);

// Grasp trials in 5-object scenes (target: p50 <= 0.5 s, p99 <= 2 s): a top-down grasp at
// the top of every object of three settled tabletop scenes (placed as the protocol places them),
// closing across its narrower horizontal side.
// Trials that stop at the geometric pre-checks are not counted; overruns are counted apart.
void BM_GraspTrialFiveObjects(benchmark::State& state) {
  static const std::vector<graspd::sim::TabletopScene> scenes = [] {
    std::vector<graspd::sim::TabletopScene> s;
    for (uint64_t seed = 1; seed <= 3; ++seed) s.push_back(graspd::sim::make_tabletop_scene(5, seed));
    return s;
  }();
  const graspd::GripperConfig gripper;
  const graspd::sim::TrialConfig config;
  std::vector<double> wall_s;
  int trials = 0, overruns = 0, successes = 0;
  for (auto _ : state) {
    for (const auto& scene : scenes) {
      for (const auto& o : scene.objects) {
        Eigen::AlignedBox3d box;
        for (const auto& v : o.mesh.vertices) box.extend((o.T_world_object * v).cast<double>());
        const bool across_x = box.sizes().x() <= box.sizes().y();
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        T.linear().col(0) = across_x ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
        T.linear().col(2) = -Eigen::Vector3d::UnitZ();
        T.linear().col(1) = T.linear().col(2).cross(T.linear().col(0));
        T.translation() = Eigen::Vector3d(box.center().x(), box.center().y(), box.max().z() - 0.02);
        const auto r = graspd::sim::run_grasp_trial(scene, T, 0.05, gripper, config);
        if (r.integrator_steps == 0) continue;  // decided by the geometric pre-checks
        ++trials;
        wall_s.push_back(r.wall_time_s);
        overruns += r.outcome == graspd::sim::TrialOutcome::Overrun;
        successes += r.outcome == graspd::sim::TrialOutcome::Success;
      }
    }
  }
  std::sort(wall_s.begin(), wall_s.end());
  const auto quantile = [&](double q) {
    return wall_s.empty() ? 0.0 : wall_s[static_cast<std::size_t>(q * static_cast<double>(wall_s.size() - 1) + 0.5)];
  };
  state.counters["trials"] = trials;
  state.counters["p50_ms"] = 1000 * quantile(0.5);
  state.counters["p99_ms"] = 1000 * quantile(0.99);
  state.counters["max_ms"] = wall_s.empty() ? 0.0 : 1000 * wall_s.back();
  state.counters["overruns"] = overruns;
  state.counters["successes"] = successes;
}
BENCHMARK(BM_GraspTrialFiveObjects)->Unit(benchmark::kMillisecond)->Iterations(1);

// The data generator's pre-sampled grasps: up to 100 antipodal grasps with robust force closure
// per object (default AntipodalConfig), over the objects of three 5-object tabletop scenes.
void BM_AntipodalSampler(benchmark::State& state) {
  static const std::vector<graspd::sim::SceneObject> objects = [] {
    std::vector<graspd::sim::SceneObject> all;
    for (uint64_t seed = 1; seed <= 3; ++seed) {
      for (auto& o : graspd::sim::make_tabletop_scene(5, seed).objects) all.push_back(std::move(o));
    }
    return all;
  }();
  const graspd::GripperConfig gripper;
  const graspd::datagen::AntipodalConfig config;
  std::size_t grasps = 0, runs = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < objects.size(); ++i) {
      grasps += graspd::datagen::sample_antipodal_grasps(objects[i].mesh, gripper, config, i).size();
    }
    ++runs;
  }
  state.counters["objects"] = static_cast<double>(objects.size());
  state.counters["grasps_per_object"] = static_cast<double>(grasps) / static_cast<double>(runs * objects.size());
  // Per object: the benchmark's time per iteration divided by the objects (see "objects").
}
BENCHMARK(BM_AntipodalSampler)->Unit(benchmark::kMillisecond);

// The data generator's clearance labels: every pre-sampled grasp of every object of a 5-object
// tabletop scene, 12 rotations each against the whole scene (GraspClearance).
void BM_HingeLabels(benchmark::State& state) {
  static const graspd::sim::TabletopScene scene = graspd::sim::make_tabletop_scene(5, 1);
  const graspd::GripperConfig gripper;
  static const std::vector<std::vector<graspd::datagen::AntipodalGrasp>> grasps = [&] {
    std::vector<std::vector<graspd::datagen::AntipodalGrasp>> g;
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
      g.push_back(graspd::datagen::sample_antipodal_grasps(scene.objects[i].mesh, gripper, {}, i));
    }
    return g;
  }();
  const graspd::sim::GraspClearance clearance(scene, gripper);
  std::size_t labelled = 0, positive = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < grasps.size(); ++i) {
      const Eigen::Isometry3d T = scene.objects[i].T_world_object.cast<double>();
      for (const auto& g : grasps[i]) {
        positive += graspd::datagen::label_hinges(clearance, i, g, T).any();
        ++labelled;
      }
    }
  }
  state.counters["grasps"] = static_cast<double>(labelled) / static_cast<double>(state.iterations());
  state.counters["positive_share"] = labelled ? static_cast<double>(positive) / static_cast<double>(labelled) : 0.0;
}
BENCHMARK(BM_HingeLabels)->Unit(benchmark::kMillisecond);

// How far the geometric labels can be trusted: the labels of three 5-object tabletop scenes,
// a tenth of them also tried in the Simbody trial (positives at their label orientation,
// negatives at rotation 0).
void BM_LabelPhysicsAgreement(benchmark::State& state) {
  const graspd::GripperConfig gripper;
  graspd::datagen::LabelConfig config;
  config.physics_share = 0.1;
  graspd::datagen::PhysicsAgreement total;
  int grasps = 0, positives = 0;
  for (auto _ : state) {
    for (uint64_t seed = 1; seed <= 3; ++seed) {
      const auto labels = graspd::datagen::label_scene(graspd::sim::make_tabletop_scene(5, seed), gripper, config, seed);
      grasps += static_cast<int>(labels.grasps.size());
      positives += labels.positives();
      total.positives += labels.physics.positives;
      total.positives_lifted += labels.physics.positives_lifted;
      total.negatives += labels.physics.negatives;
      total.negatives_lifted += labels.physics.negatives_lifted;
      total.overruns += labels.physics.overruns;
    }
  }
  state.counters["grasps"] = grasps;
  state.counters["positive_share"] = grasps ? static_cast<double>(positives) / grasps : 0.0;
  state.counters["tried"] = total.tried();
  state.counters["positives_lifted"] = total.positives ? static_cast<double>(total.positives_lifted) / total.positives : 0.0;
  state.counters["negatives_lifted"] = total.negatives ? static_cast<double>(total.negatives_lifted) / total.negatives : 0.0;
  state.counters["agreement"] = total.agreement();
  state.counters["overruns"] = total.overruns;
}
BENCHMARK(BM_LabelPhysicsAgreement)->Unit(benchmark::kMillisecond)->Iterations(1);

// One labelled image of a labelled 5-object scene (target: >= 3 per second): the camera
// on the thesis's sphere, the clean render, the sensor noise, the labels projected into it.
void BM_LabelledImage(benchmark::State& state) {
  static const graspd::sim::TabletopScene scene = graspd::sim::make_tabletop_scene(5, 1);
  const graspd::GripperConfig gripper;
  graspd::datagen::LabelConfig config;
  config.physics_share = 0;
  static const graspd::datagen::SceneLabels labels = graspd::datagen::label_scene(scene, gripper, config, 1);
  const graspd::sim::RayCastScene rays = scene.ray_cast_scene();
  const graspd::PinholeCamera camera = graspd::sim::thesis_camera();
  uint64_t k = 0;
  int positives = 0;
  for (auto _ : state) {
    const auto T = graspd::sim::camera_on_sphere(scene.workspace_centre, 0.6, 50 * M_PI / 180, 0.4 * static_cast<double>(k));
    const auto clean = rays.render(camera, T);
    const cv::Mat1f noisy = graspd::sim::add_depth_noise(clean.depth, camera.fx, {}, ++k);
    positives += graspd::datagen::project_labels(labels, scene.objects, rays, clean, noisy, camera, T, config.rotations).positives;
  }
  state.counters["positive_pixels"] = static_cast<double>(positives) / static_cast<double>(state.iterations());
  state.counters["images_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LabelledImage)->Unit(benchmark::kMillisecond)->UseRealTime();

// Whole dataset scenes with the generator's defaults (graspd-datagen generate, one job): scene k
// per iteration, written to a temporary folder; the counters are the per-scene costs and the
// images per second of one core. `graspd-datagen generate` runs one job per core.
void BM_DatasetScene(benchmark::State& state) {
  const graspd::datagen::DatasetConfig config;
  const auto dir = std::filesystem::temp_directory_path() / ("graspd-bench-dataset-" + std::to_string(getpid()));
  int k = 0;
  double scene_s = 0, grasps_s = 0, physics_s = 0, images_s = 0, images = 0;
  for (auto _ : state) {
    const auto s = graspd::datagen::generate_scene(config, nullptr, k++, dir.string());
    scene_s += s->scene_s;
    grasps_s += s->grasps_s;
    physics_s += s->physics_s;
    images_s += s->images_s;
    images += s->images;
  }
  std::filesystem::remove_all(dir);
  const double n = static_cast<double>(state.iterations());
  state.counters["scene_s"] = scene_s / n;
  state.counters["grasps_s"] = grasps_s / n;
  state.counters["physics_s"] = physics_s / n;
  state.counters["images_s"] = images_s / n;
  state.counters["per_image_ms"] = 1000 * images_s / images;
  state.counters["images_per_s"] = benchmark::Counter(images, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DatasetScene)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(8);

}  // namespace

BENCHMARK_MAIN();
