#include "graspd/ros2/config.hpp"

#include <cctype>
#include <utility>

#include "graspd/common/geometry.hpp"

#include "graspd/common/config_section.hpp"

namespace graspd {

namespace {
bool valid_ros_name(const std::string& name) {
  if (name.empty() || name.back() == '/' || name.find("//") != std::string::npos) return false;
  for (char ch : name) {
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '/')) return false;
  }
  return !std::isdigit(static_cast<unsigned char>(name[name[0] == '/' ? 1 : 0]));
}
}  // namespace

void Ros2Config::read(ConfigSection& r) {
  r.get("enabled", enabled).get("image_topic", image_topic).get("joint_states_topic", joint_states_topic)
      .get("camera_info_topic", camera_info_topic).get("poses_topic", poses_topic)
      .get("grasps_topic", grasps_topic).get("arm_plans_topic", arm_plans_topic)
      .get("base_frame", base_frame)
      .get("camera_frame", camera_frame).get("T_base_camera", T_base_camera)
      .get("pair_tolerance_s", pair_tolerance_s).get("tf_tolerance_s", tf_tolerance_s)
      .get("tf_cache_s", tf_cache_s).get("wait_s", wait_s)
      .get("max_in_flight", max_in_flight).get("log_period_s", log_period_s);
}

std::vector<std::string> Ros2Config::validate() const {
  std::vector<std::string> e;
  for (const auto& [key, name] : {std::pair<const char*, const std::string&>{"image_topic", image_topic},
                                  {"camera_info_topic", camera_info_topic},
                                  {"poses_topic", poses_topic},
                                  {"grasps_topic", grasps_topic},
                                  {"joint_states_topic", joint_states_topic},
                                  {"arm_plans_topic", arm_plans_topic}}) {
    require(e, valid_ros_name(name),
            std::string("ros2.") + key + " must be a ROS 2 topic name such as /camera/depth/image_rect_raw (got '" +
                name + "')");
  }
  require(e, !base_frame.empty(), "ros2.base_frame must not be empty");
  require(e, T_base_camera.empty() || T_base_camera.size() == 16,
          "ros2.T_base_camera must have 16 values (row-major 4x4) or be empty (use TF)");
  if (T_base_camera.size() == 16) {
    const Eigen::Matrix4d m = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(T_base_camera.data());
    if (auto why = rigid_transform_error(m)) e.push_back("ros2.T_base_camera is not a rigid transform: " + *why);
  }
  require(e, pair_tolerance_s >= 0, "ros2.pair_tolerance_s must be >= 0");
  require(e, tf_tolerance_s >= 0, "ros2.tf_tolerance_s must be >= 0");
  require(e, tf_cache_s > 0, "ros2.tf_cache_s must be > 0");
  require(e, wait_s >= 0, "ros2.wait_s must be >= 0");
  require(e, max_in_flight >= 1, "ros2.max_in_flight must be >= 1");
  require(e, log_period_s >= 0, "ros2.log_period_s must be >= 0");
  return e;
}

void Ros2Config::summarize(ConfigSummary& s) const {
  s.emit("enabled", enabled ? "true" : "false");
  if (enabled) {
    s.emit("image_topic", image_topic);
    s.emit("camera_info_topic", camera_info_topic);
    s.emit("poses_topic", poses_topic);
    s.emit("base_frame", base_frame);
    s.emit("transform", T_base_camera.empty() ? "tf" : "static");
  }
}

}  // namespace graspd
