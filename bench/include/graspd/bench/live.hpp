#pragma once
/// @file
/// The protocols through the live service: graspd-mockrobot --serve holds the world (scenes,
/// camera, physics) and sends each frame to graspd under this benchmark's request id; the
/// benchmark reads graspd's result, picks the best collision-free grasp and asks the mock robot
/// to execute it (docs/architecture.md "Processes and topics"). Everything crosses DDS.

#include <cstdint>
#include <memory>
#include <string>

#include "graspd/bench/protocol.hpp"

namespace graspd::bench {

struct LiveOptions {
  uint32_t domain_id = 0;
  std::string service;     ///< graspd's (and the mock robot's) service name; "" = the unnamed one
  std::string dds_xml;     ///< Cyclone XML; empty = graspd's built-in
  double timeout_s = 60;   ///< for graspd and the mock robot to appear, and for each answer
};

/// Connects to graspd and a graspd-mockrobot --serve on the domain.
/// @throws std::runtime_error naming what did not answer within the timeout
std::unique_ptr<Backend> make_live_backend(const ProtocolConfig& protocol, const LiveOptions& options);

/// run_protocol on the live backend.
ProtocolReport run_live(const ProtocolConfig& protocol, const LiveOptions& options,
                        const std::function<void(int, int, const ProtocolReport&)>& progress = {},
                        const std::function<void(const AttemptView&)>& on_attempt = {});

}  // namespace graspd::bench
