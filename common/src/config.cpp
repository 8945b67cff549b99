#include "graspd/common/config.hpp"

#include "graspd/common/config_section.hpp"
#include "graspd/common/gripper.hpp"

namespace graspd {

void GripperConfig::read(ConfigSection& r) {
  r.get("max_opening", max_opening).get("pregrasp_opening", pregrasp_opening)
      .get("finger_length", finger_length)
      .get("finger_thickness", finger_thickness).get("finger_width", finger_width)
      .get("fingertip_offset", fingertip_offset).get("palm_depth", palm_depth)
      .get("palm_width", palm_width).get("pregrasp_offset", pregrasp_offset)
      .get("lift_height", lift_height).get("close_force", close_force)
      .get("min_closed_width", min_closed_width);
}

std::vector<std::string> GripperConfig::validate() const {
  std::vector<std::string> e;
  require(e, max_opening > 0, "gripper.max_opening must be > 0");
  require(e, pregrasp_opening >= 0 && pregrasp_opening <= max_opening,
          "gripper.pregrasp_opening must be in [0, max_opening] (0 = max_opening)");
  require(e, finger_length > 0 && finger_thickness > 0 && finger_width > 0,
          "gripper finger dimensions must be > 0");
  require(e, fingertip_offset >= 0 && fingertip_offset < finger_length,
          "gripper.fingertip_offset must be in [0, finger_length)");
  require(e, palm_depth > 0 && palm_width > 0, "gripper palm dimensions must be > 0");
  require(e, pregrasp_offset >= 0, "gripper.pregrasp_offset must be >= 0");
  require(e, lift_height >= 0, "gripper.lift_height must be >= 0");
  require(e, close_force > 0, "gripper.close_force must be > 0");
  require(e, min_closed_width >= 0 && min_closed_width < max_opening,
          "gripper.min_closed_width must be in [0, max_opening)");
  return e;
}

void GripperConfig::summarize(ConfigSummary& s) const {
  s.emit("max_opening", max_opening);
  s.emit("pregrasp_opening", approach_opening(*this));
  s.emit("finger_length", finger_length);
  s.emit("pregrasp_offset", pregrasp_offset);
  s.emit("close_force", close_force);
}

}  // namespace graspd
