#pragma once
/// @file
/// A harness is a function of the input bytes, `graspd_fuzz_<name>`, that returns 0. The fuzz
/// build links each one with libFuzzer (entry.cpp); the test suite runs the seed corpora and the
/// regression inputs of fuzz/ through the same functions (tests/unit/fuzz).

#include <cstddef>
#include <cstdint>

namespace graspd::fuzz {
/// Inputs that went all the way through (served, loaded): the tests check that every seed does.
inline uint64_t accepted = 0;
}  // namespace graspd::fuzz

#define GRASPD_FUZZ_HARNESS(name) extern "C" int graspd_fuzz_##name(const uint8_t* data, size_t size)

GRASPD_FUZZ_HARNESS(depth_frame);
GRASPD_FUZZ_HARNESS(ros2_frame);
GRASPD_FUZZ_HARNESS(config);
GRASPD_FUZZ_HARNESS(camera_json);
GRASPD_FUZZ_HARNESS(depth_image);
GRASPD_FUZZ_HARNESS(mesh);
GRASPD_FUZZ_HARNESS(ply);
GRASPD_FUZZ_HARNESS(object_urdf);
