/// @file
/// libFuzzer's entry point for one harness (GRASPD_FUZZ_ENTRY names it, set per executable).

#include "harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) { return GRASPD_FUZZ_ENTRY(data, size); }
