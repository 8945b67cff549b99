#pragma once
/// @file
/// graspd-mockrobot --serve: the simulated world as a DDS service for benchmarks and tests. It
/// loads scenes on request, renders its camera and sends each frame to graspd under the
/// requester's request id, executes grasps in physics, and answers with ground truth on the
/// sim-only topics (idl/graspd.idl, module sim).

#include <chrono>
#include <cstdint>
#include <string>

#include "graspd/client/client.hpp"
#include "graspd/config/config.hpp"
#include "graspd/sim/head_views.hpp"

namespace graspd::mockrobot {

/// A frame as the mock robot sends it: 16UC1 millimetres, the thesis's camera, posed in the base
/// frame of a robot standing at T_world_base (the free gripper's: identity); on the head camera's
/// stream (kHeadStream) when `on_head_stream`.
formats::DepthRequest frame_request(const sim::Episode::Frame& frame, const Eigen::Isometry3d& T_world_base,
                                   bool on_head_stream);

/// The head's views into graspd through `graspd` (RobotHead): the head stream's map cleared with a
/// map request, each view a request of its own whose answer only says whether graspd took it.
/// A view without an answer in `timeout` throws.
sim::HeadStream head_stream(client::Client& graspd, std::chrono::duration<double> timeout);

/// Serves until SIGINT/SIGTERM, for the graspd of `service` ("" = the unnamed one) on the domain.
/// `timeout_s` bounds the wait for graspd at start-up. Returns the process exit code.
int serve_world(uint32_t domain_id, const std::string& service, const Config& config, double timeout_s);

}  // namespace graspd::mockrobot
