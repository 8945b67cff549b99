#pragma once
/// @file
/// Where a graspd executable finds the files graspd ships: the model, the robot descriptions and
/// the Cyclone profiles. Installed (`cmake --install`, the .deb), they are in `<prefix>/share/graspd`
/// beside the `<prefix>/bin` the executable runs from; run from a build folder, in the source tree
/// it was built from.

#include <string>

namespace graspd {

/// The directory of the running executable (graspd finds its workers there).
std::string executable_dir();

/// The folder graspd's shipped files are read from: `<executable_dir>/../share/graspd` where it
/// exists (an installed graspd), else the source tree of the build.
std::string data_dir();

/// `data_dir()/relative`, e.g. data_path("models/gpnet.onnx").
std::string data_path(const std::string& relative);

}  // namespace graspd
