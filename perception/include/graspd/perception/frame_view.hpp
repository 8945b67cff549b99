#pragma once
/// @file
/// The perception worker's adapter from the wire type to the algorithms' view of a frame.

#include "graspd/perception/depth_frame.hpp"
#include "graspd.h"

namespace graspd::perception {

/// A view of a DepthFrame sample as it arrived (borrows its buffers): what validate_frame checks.
DepthFrameView view_of(const graspd_v1_DepthFrame& frame);

}  // namespace graspd::perception
