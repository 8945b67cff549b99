#pragma once
/// @file
/// A file's fingerprint: FNV-1a (64 bit) of its bytes as 16 hex digits. Names which dataset a model
/// was trained on and which model a running service uses; not a security measure.

#include <optional>
#include <string>

namespace graspd {

/// nullopt when the file cannot be read.
std::optional<std::string> file_fingerprint(const std::string& path);

}  // namespace graspd
