/// The fuzz harnesses' inputs in the test suite: every seed of fuzz/corpus/ goes all the way
/// through its harness (a seed that stopped being valid would leave the fuzzer mutating refusals),
/// and every input the fuzzer once crashed graspd with (fuzz/regressions/<harness>/) runs without
/// a crash, an uncaught exception or a hang.

#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include <gtest/gtest.h>

#include "harness.hpp"

namespace fs = std::filesystem;

namespace {

using Harness = int (*)(const uint8_t*, size_t);

std::vector<fs::path> files_in(const fs::path& dir) {
  std::vector<fs::path> out;
  if (fs::is_directory(dir)) {
    for (const auto& e : fs::directory_iterator(dir)) {
      if (e.is_regular_file()) out.push_back(e.path());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<uint8_t> bytes_of(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct Case {
  const char* name;
  Harness run;
};

class FuzzInputs : public ::testing::TestWithParam<Case> {};

TEST_P(FuzzInputs, EverySeedGoesAllTheWayThrough) {
  const auto seeds = files_in(fs::path(GRASPD_SOURCE_DIR) / "fuzz" / "corpus" / GetParam().name);
  ASSERT_FALSE(seeds.empty()) << "no seeds for " << GetParam().name;
  for (const auto& seed : seeds) {
    const auto bytes = bytes_of(seed);
    const uint64_t before = graspd::fuzz::accepted;
    EXPECT_EQ(GetParam().run(bytes.data(), bytes.size()), 0);
    EXPECT_EQ(graspd::fuzz::accepted, before + 1) << seed << " was refused";
  }
}

TEST_P(FuzzInputs, EveryInputThatOnceCrashedRuns) {
  for (const auto& input : files_in(fs::path(GRASPD_SOURCE_DIR) / "fuzz" / "regressions" / GetParam().name)) {
    SCOPED_TRACE(input.string());
    const auto bytes = bytes_of(input);
    EXPECT_EQ(GetParam().run(bytes.data(), bytes.size()), 0);
  }
}

INSTANTIATE_TEST_SUITE_P(Harnesses, FuzzInputs,
                         ::testing::Values(Case{"depth_frame", graspd_fuzz_depth_frame},
                                           Case{"ros2_frame", graspd_fuzz_ros2_frame},
                                           Case{"config", graspd_fuzz_config},
                                           Case{"camera_json", graspd_fuzz_camera_json},
                                           Case{"depth_image", graspd_fuzz_depth_image},
                                           Case{"mesh", graspd_fuzz_mesh}, Case{"ply", graspd_fuzz_ply},
                                           Case{"object_urdf", graspd_fuzz_object_urdf}),
                         [](const auto& p) { return std::string(p.param.name); });

}  // namespace
