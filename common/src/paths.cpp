#include "graspd/common/paths.hpp"

#include <unistd.h>

#include <filesystem>
#include <stdexcept>

namespace graspd {

std::string executable_dir() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n <= 0) throw std::runtime_error("cannot read /proc/self/exe");
  return std::filesystem::path(std::string(buf, static_cast<size_t>(n))).parent_path().string();
}

std::string data_dir() {
  // GRASPD_INSTALL_DATA_FROM_BIN: the installed data folder relative to the installed bin folder
  // ("../share/graspd" for the FHS layout), from CMake's install directories.
  const auto installed = std::filesystem::path(executable_dir()) / GRASPD_INSTALL_DATA_FROM_BIN;
  std::error_code ec;
  if (std::filesystem::is_directory(installed, ec)) return installed.lexically_normal().string();
  return GRASPD_SOURCE_DIR;
}

std::string data_path(const std::string& relative) { return (std::filesystem::path(data_dir()) / relative).string(); }

}  // namespace graspd
