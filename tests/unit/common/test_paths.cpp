#include "graspd/common/paths.hpp"

#include <filesystem>

#include <gtest/gtest.h>

namespace graspd {
namespace {

namespace fs = std::filesystem;

// A test runs from the build folder, which has no share/graspd beside its bin: the shipped files
// are read from the source tree (an installed graspd: tests/integration/test_install.cpp).
TEST(Paths, ABuiltExecutableReadsTheShippedFilesFromTheSourceTree) {
  EXPECT_EQ(fs::weakly_canonical(data_dir()), fs::weakly_canonical(GRASPD_SOURCE_DIR));
  EXPECT_TRUE(fs::exists(data_path("models/gpnet.onnx")));
  EXPECT_TRUE(fs::exists(data_path("models/robots/tiago_like.yaml")));
}

TEST(Paths, TheExecutableDirIsAnAbsoluteExistingDirectory) {
  const fs::path dir = executable_dir();
  EXPECT_TRUE(dir.is_absolute());
  EXPECT_TRUE(fs::is_directory(dir));
}

}  // namespace
}  // namespace graspd
