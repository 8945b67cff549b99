#pragma once
/// @file
/// The command-line tools as a user runs them: input files written into a scratch folder, the
/// tool run as a child process, its exit status, stdout and stderr captured.

#include <sys/wait.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "graspd/formats/files.hpp"
#include "graspd/testing/scratch_dir.hpp"

namespace graspd::integration {

using testing::scratch_dir;

struct CommandRun {
  int exit_code = -1;  ///< -1 when it did not exit normally
  std::string out;     ///< stdout
  std::string err;     ///< stderr
  double seconds = 0;  ///< wall-clock time it ran
};

/// Runs `command` through the shell and waits for it.
inline CommandRun run_command(const std::string& command) {
  CommandRun r;
  const std::filesystem::path err_file =
      std::filesystem::path(::testing::TempDir()) / ("graspd_stderr_" + std::to_string(getpid()) + ".txt");
  const auto start = std::chrono::steady_clock::now();
  FILE* p = popen((command + " 2>" + err_file.string()).c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int status = pclose(p);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream err(err_file);
  r.err.assign(std::istreambuf_iterator<char>(err), std::istreambuf_iterator<char>());
  std::filesystem::remove(err_file);
  return r;
}

/// The files a user hands graspctl for one request.
struct RequestFiles {
  std::string depth;   ///< 16-bit PNG in millimetres (or 32-bit float TIFF in metres)
  std::string camera;  ///< camera JSON
};

/// Writes the request's depth image and camera JSON into `dir`.
inline RequestFiles write_request_files(const std::filesystem::path& dir, const formats::DepthRequest& request) {
  RequestFiles f{(dir / "depth.png").string(), (dir / "camera.json").string()};
  EXPECT_TRUE(cv::imwrite(f.depth, request.depth)) << f.depth;
  std::ofstream(f.camera) << formats::camera_to_json(request.camera).dump();
  return f;
}

}  // namespace graspd::integration
