// Micro-benchmarks of the algorithms on one 640x480 frame of the box scene (Google Benchmark).
#include <benchmark/benchmark.h>

#include <octomap/OcTree.h>

#include "graspd/common/config.hpp"
#include "graspd/inference/analytic_proposer.hpp"
#include "graspd/perception/collision_map.hpp"
#include "graspd/planner/grasp_checker.hpp"
#include "graspd/testing/scenes.hpp"

namespace {

struct Frame {
  graspd::Config config;
  graspd::testing::Rendering rendering;
  graspd::client::DepthRequest request;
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
  cv::Mat1f depth;
  f.request.depth.convertTo(depth, CV_32F, 0.001);
  depth.setTo(std::numeric_limits<float>::quiet_NaN(), f.request.depth == 0);
  graspd::inference::DepthInput in{depth, graspd::testing::thesis_camera(), {}};
  size_t n = 0;
  for (auto _ : state) n = proposer.propose(in).size();
  state.counters["proposals"] = static_cast<double>(n);
}
BENCHMARK(BM_AnalyticProposerMillimetres)->Unit(benchmark::kMillisecond);

void BM_CollisionMap(benchmark::State& state) {
  const auto& f = frame();
  for (auto _ : state) {
    auto tree = graspd::perception::build_collision_map(f.rendering.depth, graspd::testing::thesis_camera(),
                                                        f.request.camera.T_base_camera,
                                                        f.config.perception.octomap_resolution,
                                                        f.config.perception.octomap_pixel_stride);
    benchmark::DoNotOptimize(tree.get());
  }
}
BENCHMARK(BM_CollisionMap)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
