#pragma once
/// @file
/// The named test scenes (objects on a table, base frame = world, table top at z = 0) and the
/// frame a client would send for them.

#include <string>

#include "graspd/formats/frame.hpp"
#include "graspd/testing/raycast.hpp"

namespace graspd::testing {

/// "box" (5 x 7 x 10 cm standing), "cylinder" (r 3 cm, h 12 cm standing), "wide-box"
/// (20 x 20 x 15 cm, wider than the gripper every way), "empty" (the table alone).
/// @throws std::invalid_argument for an unknown name
Scene named_scene(const std::string& name, double yaw_rad = 0.35);

/// The view used by tests and the demo: distance d, polar angle phi, azimuth theta around the
/// point 5 cm above the table centre.
struct View {
  double distance = 0.6;
  double phi = 0.87;    ///< rad from the vertical (50 deg)
  double theta = 0.6;   ///< rad
};

/// Renders the scene and packs it as a 16UC1 request (millimetres), as a camera driver would.
formats::DepthRequest make_request(const Scene& scene, const View& view, Rendering* rendering = nullptr);

}  // namespace graspd::testing
