#pragma once
/// @file
/// A folder of its own for each test that writes files.

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace graspd::testing {

/// An empty folder for the running test, named after it (removed and made again).
inline std::filesystem::path scratch_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) /
                                    ("graspd_" + std::string(info->test_suite_name()) + "_" + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace graspd::testing
