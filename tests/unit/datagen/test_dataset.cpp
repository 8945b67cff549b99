// The dataset generator and its on-disk format (datagen/dataset.hpp, dataset_format.hpp).

#include "graspd/datagen/dataset.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "graspd/datagen/dataset_format.hpp"
#include "graspd/testing/scratch_dir.hpp"

namespace graspd::datagen {
namespace {

namespace fs = std::filesystem;

/// A small dataset: few grasps and images, some physics.
DatasetConfig small_config() {
  DatasetConfig c;
  c.seed = 7;
  c.images_per_scene = 2;
  c.max_objects = 2;
  c.labels.antipodal.max_grasps = 20;
  c.labels.physics_share = 0.05;
  return c;
}

std::string file_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// scene.json without its timings, which are the one thing that may differ between runs.
nlohmann::json without_timings(nlohmann::json scene) {
  scene.erase("seconds");
  return scene;
}

/// Every file of both scene folders is the same (scene.json up to timings).
void expect_same_scene(const std::string& a, const std::string& b) {
  int files = 0;
  for (const auto& entry : fs::directory_iterator(a)) {
    const fs::path other = fs::path(b) / entry.path().filename();
    ASSERT_TRUE(fs::exists(other)) << other;
    if (entry.path().filename() == "scene.json") {
      EXPECT_EQ(without_timings(nlohmann::json::parse(file_text(entry.path()))),
                without_timings(nlohmann::json::parse(file_text(other))));
    } else {
      EXPECT_EQ(file_text(entry.path()), file_text(other)) << entry.path() << " differs";
    }
    ++files;
  }
  EXPECT_EQ(files, 1 + 3 * 2);  // scene.json and three files per image
}

/// The stored turns hold the label: it is one of the clear ones.
void expect_turns_hold_the_label(const PositivePixel& p, int rotations) {
  ASSERT_EQ(static_cast<int>(p.turns), rotations);
  const Eigen::Quaternionf label(p.qw, p.qx, p.qy, p.qz), turn0(p.turn0_w, p.turn0_x, p.turn0_y, p.turn0_z);
  bool found = false;
  for (int j = 0; j < rotations; ++j) {
    const Eigen::Quaternionf q =
        turn0 * Eigen::Quaternionf(Eigen::AngleAxisf(2 * static_cast<float>(M_PI) * j / rotations, Eigen::Vector3f::UnitX()));
    if (std::abs(q.dot(label)) > 1 - 1e-4f) {
      EXPECT_TRUE((p.clear_turns >> j) & 1u) << "the label is turn " << j << ", which is not clear";
      found = true;
    }
  }
  EXPECT_TRUE(found) << "the label is none of the turns";
  const auto good = equally_good_orientations(p);
  EXPECT_EQ(good.size() % 2, 0u) << "each with its half turn";
  EXPECT_LE(good.size(), static_cast<size_t>(2 * rotations));
}

TEST(Dataset, TheSameSeedGivesTheSameScenesAndAnotherSeedOthers) {
  const fs::path dir = testing::scratch_dir();
  const DatasetConfig c = small_config();
  for (int scene : {0, 1}) {
    ASSERT_TRUE(generate_scene(c, nullptr, scene, (dir / "a").string()));
    ASSERT_TRUE(generate_scene(c, nullptr, scene, (dir / "b").string()));
  }
  for (int scene : {0, 1}) expect_same_scene(scene_dir((dir / "a").string(), scene), scene_dir((dir / "b").string(), scene));
  // Scenes of one seed differ from each other, and from the same index of another seed.
  DatasetConfig other = c;
  other.seed = 8;
  ASSERT_TRUE(generate_scene(other, nullptr, 0, (dir / "c").string()));
  const std::string depth = "00_depth.png";
  EXPECT_NE(file_text(fs::path(scene_dir((dir / "a").string(), 0)) / depth),
            file_text(fs::path(scene_dir((dir / "a").string(), 1)) / depth));
  EXPECT_NE(file_text(fs::path(scene_dir((dir / "a").string(), 0)) / depth),
            file_text(fs::path(scene_dir((dir / "c").string(), 0)) / depth));
}

// A defect of the first dataset: the choice of a domestic scene and the furniture type were the
// same first draw of one stream, so domestic scenes were only tables and round tables.
TEST(Dataset, DomesticScenesDrawEveryFurnitureTypeAndAboutTheirShareOfScenes) {
  DatasetConfig c;
  std::map<std::string, int> kinds;
  int domestic = 0;
  for (int i = 0; i < 200; ++i) {
    const ScenePlan plan = plan_scene(c, i);
    if (!plan.domestic) continue;
    ++domestic;
    std::mt19937_64 rng(plan.seed);  // as make_domestic_scene draws its furniture
    ++kinds[sim::make_random_furniture(rng).kind];
  }
  EXPECT_NEAR(domestic, 100, 25);
  for (const char* kind : {"table", "round_table", "shelf", "sideboard"}) EXPECT_GE(kinds[kind], 10) << kind;
}

TEST(Dataset, StoredImagesHoldTheLabelsTheGeneratorCounted) {
  const fs::path dir = testing::scratch_dir();
  DatasetConfig c = small_config();
  c.domestic_share = 0;
  c.min_objects = c.max_objects = 3;
  c.labels.physics_share = 0;
  const auto summary = generate_scene(c, nullptr, 0, dir.string());
  ASSERT_TRUE(summary);
  EXPECT_EQ(summary->kind, "tabletop");
  EXPECT_EQ(summary->objects, 3);
  EXPECT_EQ(summary->grasps, 60);
  EXPECT_EQ(summary->images, 2);
  EXPECT_EQ(summary->physics.tried(), 0);
  ASSERT_GT(summary->positive_pixels, 0);

  const std::string folder = scene_dir(dir.string(), 0);
  auto scene = read_scene_json(folder);
  ASSERT_TRUE(scene && *scene) << (scene ? "not finished" : scene.error());
  EXPECT_EQ(without_timings(**scene)["positive_pixels"], summary->positive_pixels);
  ASSERT_EQ((**scene)["image_list"].size(), 2u);
  ASSERT_EQ((**scene)["object_list"].size(), 3u);
  long positives = 0, negatives = 0;
  for (int i = 0; i < 2; ++i) {
    auto image = read_image(folder, i);
    ASSERT_TRUE(image) << image.error();
    ASSERT_EQ(image->depth.size(), cv::Size(640, 480));
    EXPECT_EQ(static_cast<long>(image->positives.size()), (**scene)["image_list"][i]["positive_pixels"].get<long>());
    positives += static_cast<long>(image->positives.size());
    negatives += cv::countNonZero(image->label == static_cast<uint8_t>(PixelLabel::Negative));
    EXPECT_EQ(cv::countNonZero(image->label == static_cast<uint8_t>(PixelLabel::Positive)),
              static_cast<int>(image->positives.size()));
    for (const PositivePixel& p : image->positives) {
      // A positive has a valid depth reading in range, a unit quaternion, a width the gripper opens to.
      const float z = image->depth(static_cast<int>(p.v), static_cast<int>(p.u));
      EXPECT_TRUE(z >= c.image.min_depth && z <= c.image.max_depth) << z;
      EXPECT_NEAR(std::sqrt(p.qw * p.qw + p.qx * p.qx + p.qy * p.qy + p.qz * p.qz), 1.0, 1e-5);
      EXPECT_GT(p.width, 0);
      EXPECT_LE(p.width, c.gripper.max_opening);
      EXPECT_GE(p.quality, c.labels.antipodal.min_quality);
      expect_turns_hold_the_label(p, c.labels.rotations);
    }
    const ImageLabels labels = to_image_labels(*image);
    EXPECT_EQ(labels.positives, static_cast<int>(image->positives.size()));
    if (!image->positives.empty()) {
      const PositivePixel& p = image->positives.front();
      EXPECT_FLOAT_EQ(labels.width(static_cast<int>(p.v), static_cast<int>(p.u)), p.width);
    }
  }
  EXPECT_EQ(positives, summary->positive_pixels);
  EXPECT_EQ(negatives, summary->negative_pixels);
}

TEST(Dataset, EquallyGoodOrientationsAreTheInnerClearTurnsAndTheirHalfTurns) {
  // Turns 0..5 of 12 clear: 1..4 lie inside the run; the label is the run's middle (turn 2).
  PositivePixel p;
  const Eigen::Quaternionf turn0(Eigen::AngleAxisf(0.7f, Eigen::Vector3f(1, 2, 3).normalized()));
  const auto turn = [&](int j) {
    return turn0 * Eigen::Quaternionf(Eigen::AngleAxisf(2 * static_cast<float>(M_PI) * j / 12, Eigen::Vector3f::UnitX()));
  };
  const Eigen::Quaternionf label = turn(2);
  p.qw = label.w(), p.qx = label.x(), p.qy = label.y(), p.qz = label.z();
  p.turn0_w = turn0.w(), p.turn0_x = turn0.x(), p.turn0_y = turn0.y(), p.turn0_z = turn0.z();
  p.clear_turns = 0b111111;
  p.turns = 12;
  const auto good = equally_good_orientations(p);
  ASSERT_EQ(good.size(), 8u);  // turns 1, 2, 3, 4 and each turned 180 deg about its approach
  EXPECT_GT(std::abs(good.front().dot(label)), 1 - 1e-6f) << "the label comes first";
  const Eigen::Quaternionf half(Eigen::AngleAxisf(static_cast<float>(M_PI), Eigen::Vector3f::UnitZ()));
  for (int j : {1, 2, 3, 4}) {
    for (const Eigen::Quaternionf& q : {turn(j), Eigen::Quaternionf(turn(j) * half)}) {
      EXPECT_TRUE(std::any_of(good.begin(), good.end(), [&](const auto& g) { return std::abs(g.dot(q)) > 1 - 1e-5f; }))
          << "turn " << j;
    }
  }
  for (int j : {0, 5, 6}) {
    EXPECT_FALSE(std::any_of(good.begin(), good.end(), [&](const auto& g) { return std::abs(g.dot(turn(j))) > 1 - 1e-5f; }))
        << "turn " << j << " is beside a blocked turn or blocked";
  }
  // A lone clear turn: only the label and its half turn.
  p.clear_turns = 1u << 2;
  EXPECT_EQ(equally_good_orientations(p).size(), 2u);
}

TEST(Dataset, AStoppedSceneIsLeftUnfinishedAndMadeAgainTheSame) {
  const fs::path dir = testing::scratch_dir();
  const DatasetConfig c = small_config();
  int asked = 0;
  // Stops at the second question: after the labels, before the first image.
  EXPECT_FALSE(generate_scene(c, nullptr, 0, (dir / "stopped").string(), [&] { return ++asked > 1; }));
  EXPECT_GT(asked, 1);
  auto unfinished = read_scene_json(scene_dir((dir / "stopped").string(), 0));
  ASSERT_TRUE(unfinished);
  EXPECT_FALSE(*unfinished) << "a stopped scene has no scene.json";
  ASSERT_TRUE(generate_scene(c, nullptr, 0, (dir / "stopped").string()));
  ASSERT_TRUE(generate_scene(c, nullptr, 0, (dir / "whole").string()));
  expect_same_scene(scene_dir((dir / "stopped").string(), 0), scene_dir((dir / "whole").string(), 0));
}

TEST(Dataset, TheConfigRoundTripsThroughTheManifest) {
  const fs::path dir = testing::scratch_dir();
  DatasetConfig c = small_config();
  c.domestic_share = 0.25;
  c.gripper.max_opening = 0.1;
  c.labels.rotations = 8;
  c.object_scaling = sim::ObjectScaling::gripper_fit;
  Manifest m;
  m.generator = to_json(c);
  m.commit = "abc";
  m.camera = sim::thesis_camera();
  m.scenes = 12;
  ASSERT_TRUE(write_manifest(dir.string(), m));
  auto back = read_manifest(dir.string());
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(back->commit, "abc");
  EXPECT_EQ(back->scenes, 12);
  EXPECT_DOUBLE_EQ(back->camera.fx, m.camera.fx);
  EXPECT_EQ(to_json(dataset_config_from_json(back->generator)), to_json(c));
  EXPECT_NE(to_json(c), to_json(small_config()));
}

TEST(Dataset, BrokenFilesAreRefusedWithTheirName) {
  const fs::path dir = testing::scratch_dir();
  EXPECT_NE(read_manifest(dir.string()).error().find("manifest.json"), std::string::npos);
  std::ofstream(dir / "manifest.json") << "{\"format\": \"something else\"}";
  EXPECT_NE(read_manifest(dir.string()).error().find("not a graspd dataset"), std::string::npos);
  std::ofstream(dir / "manifest.json") << "{ not json";
  EXPECT_NE(read_manifest(dir.string()).error().find("not valid JSON"), std::string::npos);

  DatasetConfig c = small_config();
  c.domestic_share = 0;
  c.labels.physics_share = 0;
  ASSERT_TRUE(generate_scene(c, nullptr, 0, dir.string()));
  const std::string folder = scene_dir(dir.string(), 0);
  ASSERT_TRUE(read_image(folder, 0));
  EXPECT_FALSE(read_image(folder, 5));  // no such image
  // A positives file cut mid-record, and one whose pixel the label image does not mark.
  const std::string positives = image_file(folder, 0, "positives.f32");
  std::ofstream(positives, std::ios::binary | std::ios::app) << "xyz";
  auto cut = read_image(folder, 0);
  ASSERT_FALSE(cut);
  EXPECT_NE(cut.error().find("whole number"), std::string::npos) << cut.error();
  const PositivePixel stray{0, 0, 1, 0, 0, 0, 0.05f, 1};
  std::ofstream(positives, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(&stray), sizeof stray);
  auto unmarked = read_image(folder, 0);
  ASSERT_FALSE(unmarked);
  EXPECT_NE(unmarked.error().find("does not mark"), std::string::npos) << unmarked.error();
}

TEST(Dataset, BadConfigurationsAreRefused) {
  DatasetConfig c = small_config();
  c.min_objects = 3;
  c.max_objects = 2;
  EXPECT_FALSE(c.validate().empty());
  EXPECT_THROW(generate_scene(c, nullptr, 0, testing::scratch_dir().string()), std::invalid_argument);
  c = small_config();
  c.images_per_scene = 0;
  EXPECT_FALSE(c.validate().empty());
  c = small_config();
  c.domestic_share = 1.5;
  EXPECT_FALSE(c.validate().empty());
  EXPECT_TRUE(small_config().validate().empty());
}

}  // namespace
}  // namespace graspd::datagen
