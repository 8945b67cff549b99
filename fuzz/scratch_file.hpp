#pragma once
/// @file
/// The loaders a user points at a file take a path: the harnesses write each input to a file of
/// their own in /dev/shm (memory, no disk) and hand the loader its path.

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace graspd::fuzz {

/// A folder of this process in /dev/shm (else the temporary folder), removed at exit.
class ScratchDir {
 public:
  ScratchDir() {
    const std::filesystem::path shm = "/dev/shm";
    const auto base = std::filesystem::is_directory(shm) ? shm : std::filesystem::temp_directory_path();
    path_ = base / ("graspd-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }

  /// Writes `size` bytes to `name` in the folder (creating its parent folders); returns its path.
  std::string write(const std::string& name, const uint8_t* data, size_t size) const {
    const auto file = path_ / name;
    std::filesystem::create_directories(file.parent_path());
    std::ofstream(file, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data),
                                                                  static_cast<std::streamsize>(size));
    return file.string();
  }

 private:
  std::filesystem::path path_;
};

}  // namespace graspd::fuzz
