#pragma once
/// @file
/// graspd-mockrobot --serve: the simulated world as a DDS service for benchmarks and tests. It
/// loads scenes on request, renders its camera and sends each frame to graspd under the
/// requester's request id, executes grasps in physics, and answers with ground truth on the
/// sim-only topics (idl/graspd.idl, module sim).

#include <cstdint>
#include <string>

#include "graspd/common/config.hpp"

namespace graspd::sim {

/// Serves until SIGINT/SIGTERM, for the graspd of `service` ("" = the unnamed one) on the domain.
/// `timeout_s` bounds the wait for graspd at start-up. Returns the process exit code.
int serve_world(uint32_t domain_id, const std::string& service, const Config& config, double timeout_s);

}  // namespace graspd::sim
