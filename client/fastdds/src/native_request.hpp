#pragma once
/// @file
/// `native`: one DepthFrame on graspd/v1/depth_frame, its GraspResult from graspd/v1/grasp_result,
/// printed as graspctl's result JSON (README.md "Using the service").

#include <cstdint>
#include <string>

#include "participant.hpp"

namespace graspd::fastdds {

struct NativeOptions {
  std::string depth_file;
  std::string camera_file;
  uint32_t domain = 0;
  std::string service;      ///< graspd's service name (its DDS partition); empty = the unnamed service
  double timeout_s = 10.0;  ///< for graspd to appear and answer, together
  uint64_t request_id = 0;  ///< 0 = (pid << 32) | 1
  TransportOptions transport;
};

/// A request id unique to this process whose bit 63 is clear (graspd's ROS 2 front end owns it).
uint64_t default_request_id();

/// Sends the frame, waits for its result, prints it on stdout; returns the exit status (exit_codes.hpp).
int run_native(const NativeOptions& options);

}  // namespace graspd::fastdds
