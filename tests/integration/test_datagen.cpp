// graspd-datagen as a user runs it: generate, stop it, continue it, look at what it made.

#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "command_line.hpp"
#include "daemon_fixture.hpp"
#include "graspd/service/child_process.hpp"

namespace graspd::integration {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

std::string datagen() { return bin_dir() + "/graspd-datagen"; }

/// Small scenes: few grasps and images, a little physics.
const std::vector<std::string> kSmall = {"--images-per-scene", "2", "--grasps-per-object", "10", "--objects",
                                         "1", "2", "--physics-share", "0.05", "--seed", "3", "--log-level", "warn"};

std::string joined(const std::vector<std::string>& args) {
  std::string s;
  for (const auto& a : args) s += " " + a;
  return s;
}

/// The files of a dataset's scenes (scene.json up to its timings), by path.
std::map<std::string, std::string> dataset_files(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir / "scenes")) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path(), std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (e.path().filename() == "scene.json") {
      auto j = nlohmann::json::parse(text);
      j.erase("seconds");
      text = j.dump();
    }
    files[fs::relative(e.path(), dir).string()] = text;
  }
  return files;
}

TEST(Datagen, AnInterruptedRunContinuesToTheSameDatasetAndInfoAndShowReadIt) {
  const fs::path dir = scratch_dir();
  // Uninterrupted, one job.
  const auto whole = run_command(datagen() + " generate --out " + (dir / "whole").string() + " --scenes 3 --jobs 1" +
                                 joined(kSmall));
  ASSERT_EQ(whole.exit_code, 0) << whole.err;

  // Two jobs, SIGTERM once the first scene is finished, then the same command again.
  std::vector<std::string> args = {"generate", "--out", (dir / "resumed").string(), "--scenes", "3", "--jobs", "2"};
  args.insert(args.end(), kSmall.begin(), kSmall.end());
  {
    service::ChildProcess first(datagen(), args);
    const fs::path first_scene = dir / "resumed" / "scenes" / "000000" / "scene.json";
    std::optional<std::string> exit;
    for (int i = 0; i < 6000 && !exit && !fs::exists(first_scene); ++i) {
      std::this_thread::sleep_for(10ms);
      exit = first.poll();
    }
    first.signal(SIGTERM);
    for (int i = 0; i < 3000 && !exit; ++i) {
      std::this_thread::sleep_for(10ms);
      exit = first.poll();
    }
    ASSERT_TRUE(exit) << "graspd-datagen did not stop within 30 s of SIGTERM";
    EXPECT_EQ(*exit, "exited with 0");
  }
  const auto resumed = run_command(datagen() + joined(args));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(dataset_files(dir / "resumed"), dataset_files(dir / "whole"));

  // Other settings on the same folder are refused, naming the one that differs.
  const auto other = run_command(datagen() + joined(args) + " --domestic-share 0.2");
  EXPECT_EQ(other.exit_code, 1);
  EXPECT_NE(other.err.find("domestic_share is 0.5 there, 0.2 asked for"), std::string::npos) << other.err;

  const auto info = run_command(datagen() + " info --json " + (dir / "whole").string());
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const auto j = nlohmann::json::parse(info.out);
  EXPECT_EQ(j["scenes"], 3);
  EXPECT_EQ(j["images"], 6);
  EXPECT_GT(j["positive_pixels"].get<long>(), 0);
  EXPECT_EQ(j["generator"]["seed"], 3);
  EXPECT_EQ(run_command(datagen() + " info " + (dir / "whole").string()).exit_code, 0);

  const fs::path png = dir / "pictures" / "labels.png";
  const auto show = run_command(datagen() + " show " + (dir / "whole").string() + " --scene 1 --image 1 --out " +
                                png.string());
  ASSERT_EQ(show.exit_code, 0) << show.err;
  const cv::Mat picture = cv::imread(png.string());
  EXPECT_EQ(picture.size(), cv::Size(640, 480));
  const auto missing = run_command(datagen() + " show " + (dir / "whole").string() + " --scene 7 --out " + png.string());
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("000007"), std::string::npos) << missing.err;
}

TEST(Datagen, HelpNamesTheCommandsAndBadOptionsAreRefused) {
  const auto help = run_command(datagen() + " --help");
  EXPECT_EQ(help.exit_code, 0);
  for (const char* word : {"generate", "show", "info"}) EXPECT_NE(help.out.find(word), std::string::npos) << word;
  const auto bad = run_command(datagen() + " generate --out " + (scratch_dir() / "d").string() + " --objects 3 2");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("objects per tabletop scene"), std::string::npos) << bad.err;
  const auto not_a_dataset = run_command(datagen() + " info " + scratch_dir().string());
  EXPECT_EQ(not_a_dataset.exit_code, 1);
  EXPECT_NE(not_a_dataset.err.find("manifest.json"), std::string::npos) << not_a_dataset.err;
}

}  // namespace
}  // namespace graspd::integration
