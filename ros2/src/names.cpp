#include "graspd/ros2/names.hpp"

#include "graspd/common/topics.hpp"

namespace graspd::ros2 {

std::string dds_topic(const std::string& ros_name) {
  const std::string prefix = topics::kRosTopicPrefix;
  return ros_name.rfind('/', 0) == 0 ? prefix + ros_name : prefix + "/" + ros_name;
}

}  // namespace graspd::ros2
