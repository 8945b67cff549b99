#pragma once
/// @file
/// ROS 2 names on the DDS wire.

#include <cstdint>
#include <string>

namespace graspd::ros2 {

/// The DDS topic a ROS 2 topic travels on, as rmw_cyclonedds and rmw_fastrtps name it:
/// "/camera/depth/image_rect_raw" (or without the leading slash) -> "rt/camera/depth/image_rect_raw".
/// graspd has no node namespace, so a relative name resolves from the root.
std::string dds_topic(const std::string& ros_name);

/// Seconds of a ROS 2 builtin_interfaces/Time.
inline double seconds(int32_t sec, uint32_t nanosec) { return sec + 1e-9 * nanosec; }

}  // namespace graspd::ros2
