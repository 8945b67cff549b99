// `cmake --install` of this build: the installed graspd runs from its own prefix and reads the
// files installed beside it (the model, the robot description, the configuration), not the source
// tree's (docs/deploy.md).

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "daemon_fixture.hpp"
#include "graspd/common/fingerprint.hpp"
#include "graspd/testing/scenes.hpp"
#include "graspd/testing/scratch_dir.hpp"

namespace graspd::integration {
namespace {

using namespace std::chrono_literals;
using testing::make_request;
using testing::named_scene;
namespace fs = std::filesystem;

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// `root` + an absolute install path, the way DESTDIR places it.
fs::path under(const fs::path& root, const std::string& absolute) { return root / fs::path(absolute).relative_path(); }

class Install : public DaemonTest {
 protected:
  void TearDown() override {
    DaemonTest::TearDown();
    if (!root_.empty()) fs::remove_all(root_);  // a few hundred MB of executables
  }
  fs::path root_;
};

TEST_F(Install, TheInstalledGraspdServesWithTheFilesInstalledBesideIt) {
  root_ = testing::scratch_dir() / "root";
  const auto log = root_.parent_path() / "install.log";
  const std::string command = fmt::format("DESTDIR='{}' '{}' --install '{}' --strip > '{}' 2>&1", root_.string(),
                                          GRASPD_CMAKE_COMMAND, GRASPD_BUILD_DIR, log.string());
  ASSERT_EQ(std::system(command.c_str()), 0) << command << "\n" << read_text(log);

  const fs::path bin = under(root_, GRASPD_INSTALL_FULL_BINDIR);
  const fs::path data = under(root_, GRASPD_INSTALL_FULL_DATADIR) / "graspd";
  const fs::path etc = under(root_, GRASPD_INSTALL_FULL_SYSCONFDIR) / "graspd";
  for (const char* program : {"graspd", "graspd-perception", "graspd-inference", "graspd-planner", "graspctl",
                              "graspd-mockrobot"}) {
    EXPECT_TRUE(fs::exists(bin / program)) << bin / program;
  }
  for (const fs::path& file : {data / "models/gpnet.onnx", data / "models/robots/tiago_like.yaml",
                               data / "models/robots/tiago_like.urdf", data / "deploy/cyclonedds.xml",
                               etc / "graspd.yaml", etc / "cyclonedds.xml"}) {
    EXPECT_TRUE(fs::exists(file)) << file;
  }
  // The installed configuration is the shipped one: every key at its default.
  EXPECT_EQ(read_text(etc / "graspd.yaml"), read_text(fs::path(GRASPD_SOURCE_DIR) / "deploy/graspd.yaml"));

  // Tell the installed model from the source tree's: a doc_string appended to the installed copy
  // (ONNX ModelProto field 6; the last value of a field wins) changes its bytes, not the network.
  {
    const std::string doc = "installed by test_install.cpp";
    std::ofstream model((data / "models/gpnet.onnx").string(), std::ios::binary | std::ios::app);
    model << '\x32' << static_cast<char>(doc.size()) << doc;
  }
  const auto installed = file_fingerprint((data / "models/gpnet.onnx").string());
  ASSERT_TRUE(installed);
  ASSERT_NE(installed, file_fingerprint(std::string(GRASPD_SOURCE_DIR) + "/models/gpnet.onnx"));

  start(173, {"--config", (etc / "graspd.yaml").string()}, (bin / "graspd").string());
  auto status = client().status(5s);
  ASSERT_TRUE(status);
  EXPECT_EQ(status->proposer, "gpnet");
  EXPECT_NE(status->model.find(*installed), std::string::npos)
      << "the inference worker read " << status->model << ", not the installed model (" << *installed << ")";
  for (const auto& w : status->workers) {
    EXPECT_EQ(w.restarts, 0u) << w.name;
  }
  auto result = client().request(make_request(named_scene("box"), {}), 60s);
  ASSERT_TRUE(result) << result.error();
  EXPECT_TRUE(result->ok) << result->message;
  EXPECT_FALSE(result->grasps.empty());
}

}  // namespace
}  // namespace graspd::integration
