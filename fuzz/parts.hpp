#pragma once
/// @file
/// Inputs of several messages: a flags byte, then each message as a 32-bit little-endian length
/// and that many bytes (a length past the end takes what is left).

#include <cstdint>
#include <vector>

namespace graspd::fuzz {

struct Part {
  const uint8_t* data = nullptr;
  size_t size = 0;
};

struct Parts {
  uint8_t flags = 0;
  std::vector<Part> parts;
};

inline Parts split_parts(const uint8_t* data, size_t size, size_t count) {
  Parts out;
  size_t at = 0;
  if (at < size) out.flags = data[at++];
  for (size_t i = 0; i < count; ++i) {
    uint32_t length = 0;
    for (int b = 0; b < 4 && at < size; ++b) length |= static_cast<uint32_t>(data[at++]) << (8 * b);
    const size_t n = std::min<size_t>(length, size - at);
    out.parts.push_back({data + at, n});
    at += n;
  }
  return out;
}

/// The inverse, for the seed corpora.
inline std::vector<uint8_t> join_parts(uint8_t flags, const std::vector<std::vector<uint8_t>>& parts) {
  std::vector<uint8_t> out{flags};
  for (const auto& p : parts) {
    const auto n = static_cast<uint32_t>(p.size());
    for (int b = 0; b < 4; ++b) out.push_back(static_cast<uint8_t>(n >> (8 * b)));
    out.insert(out.end(), p.begin(), p.end());
  }
  return out;
}

}  // namespace graspd::fuzz
