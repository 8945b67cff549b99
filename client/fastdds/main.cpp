// graspd-fastdds-client: a graspd client on Fast DDS that knows graspd only through idl/*.idl.
#include <iostream>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "exit_codes.hpp"
#include "native_request.hpp"
#include "participant.hpp"
#include "ros2_camera.hpp"
#include "shutdown.hpp"

namespace {

using namespace graspd::fastdds;

constexpr uint64_t kRos2FrontEndBit = 1ull << 63;  // request ids with bit 63 set are graspd's ROS 2 front end's

void add_connection_options(CLI::App* app, uint32_t& domain, double& timeout, TransportOptions& transport) {
  app->add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
  app->add_option("--timeout", timeout, "seconds to wait for graspd and its answer, together")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app->add_option("--interface", transport.interface_address,
                  "IPv4 address of the network interface to use (graspd's default config: loopback)")
      ->capture_default_str();
  app->add_option("--peer", transport.peers,
                  "IPv4 address of a host to discover graspd on (repeatable; default: the --interface address)")
      ->allow_extra_args(false);
  app->add_option("--profile", transport.profile_file,
                  "Fast DDS XML profiles file: its default participant profile replaces --interface and --peer "
                  "(e.g. deploy/fastdds-loopback.xml, the file for ROS 2 nodes on rmw_fastrtps)")
      ->check(CLI::ExistingFile);
}

/// How the log names the transport: the interface and peers, or the profile file that replaces them.
std::string transport_text(const TransportOptions& t) {
  if (!t.profile_file.empty()) return "Fast DDS profile " + t.profile_file;
  std::string peers;
  for (const auto& p : t.peers) peers += (peers.empty() ? "" : ",") + p;
  return "interface " + t.interface_address + ", peers " + (peers.empty() ? t.interface_address : peers);
}

}  // namespace

int main(int argc, char** argv) {
  spdlog::set_default_logger(spdlog::stderr_color_mt("graspd-fastdds-client"));
  spdlog::set_pattern("graspd-fastdds-client: [%l] %v");

  CLI::App app{
      "graspd-fastdds-client: a graspd client on eProsima Fast DDS that shares only the IDL with graspd.\n"
      "Results go to stdout as one JSON object, logs to stderr. Exit status: 0 ok, 1 graspd answered "
      "with an error, 2 bad arguments or files, 3 timeout."};
  app.set_version_flag("--version", std::string("graspd-fastdds-client ") + GRASPD_VERSION);
  app.require_subcommand(1);

  NativeOptions native;
  auto* native_cmd = app.add_subcommand("native",
                                        "send one DepthFrame on graspd/v1/depth_frame and print its result "
                                        "(graspctl's result JSON)");
  native_cmd
      ->add_option("--depth", native.depth_file, "16-bit PNG (mm, or the camera's depth_unit) or 32-bit float TIFF (m)")
      ->required()
      ->check(CLI::ExistingFile);
  native_cmd->add_option("--camera", native.camera_file, "camera JSON (width, height, K, D, depth_unit, T_base_camera)")
      ->required()
      ->check(CLI::ExistingFile);
  add_connection_options(native_cmd, native.domain, native.timeout_s, native.transport);
  native_cmd->add_option("--service", native.service,
                         "graspd's service name (graspd --service; its DDS partition); default: the unnamed service");
  native_cmd
      ->add_option("--request-id", native.request_id, "request id (default: (pid << 32) | 1; bit 63 must be clear)")
      ->check(CLI::Range(uint64_t{1}, kRos2FrontEndBit - 1));

  Ros2Options ros2;
  std::string tf_mode = "static", stamp_text;
  auto* ros2_cmd = app.add_subcommand("ros2",
                                      "play a ROS 2 depth camera (image, camera_info, TF) on rt/ topics and "
                                      "print graspd's PoseArray and GraspArray for the image");
  ros2_cmd
      ->add_option("--depth", ros2.depth_file, "16-bit PNG (mm, or the camera's depth_unit) or 32-bit float TIFF (m)")
      ->required()
      ->check(CLI::ExistingFile);
  ros2_cmd->add_option("--camera", ros2.camera_file, "camera JSON (width, height, K, D, depth_unit, T_base_camera)")
      ->required()
      ->check(CLI::ExistingFile);
  add_connection_options(ros2_cmd, ros2.domain, ros2.timeout_s, ros2.transport);
  ros2_cmd->add_option("--image-topic", ros2.image_topic, "ROS 2 topic of the sensor_msgs/Image")
      ->capture_default_str();
  ros2_cmd->add_option("--camera-info-topic", ros2.camera_info_topic, "ROS 2 topic of the sensor_msgs/CameraInfo")
      ->capture_default_str();
  ros2_cmd->add_option("--poses-topic", ros2.poses_topic, "ROS 2 topic of graspd's geometry_msgs/PoseArray")
      ->capture_default_str();
  ros2_cmd->add_option("--grasps-topic", ros2.grasps_topic, "ROS 2 topic of graspd's graspd_msgs/GraspArray")
      ->capture_default_str();
  ros2_cmd->add_option("--base-frame", ros2.base_frame, "parent frame of the camera transform")->capture_default_str();
  ros2_cmd->add_option("--camera-frame", ros2.camera_frame, "frame_id of the image (the camera optical frame)")
      ->capture_default_str();
  ros2_cmd
      ->add_option("--tf", tf_mode, "T_base_camera on rt/tf_static (latched), on rt/tf around the image, or not at all")
      ->check(CLI::IsMember({"static", "dynamic", "none"}))
      ->capture_default_str();
  ros2_cmd->add_option("--stamp", stamp_text, "header stamp of the image, SEC.FRACTION in seconds (default: now)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);  // prints the help, the version or what is wrong
    return rc == 0 ? kExitOk : kExitBadInput;
  }
  install_shutdown_handlers();
  route_fastdds_log_to_stderr();

  try {
    if (*native_cmd) {
      spdlog::info("native: domain {}, timeout {} s, {}, depth {}, camera {}", native.domain,
                   native.timeout_s, transport_text(native.transport),
                   native.depth_file, native.camera_file);
      return run_native(native);
    }
    ros2.tf = tf_mode == "dynamic" ? TfMode::kDynamic : tf_mode == "none" ? TfMode::kNone : TfMode::kStatic;
    if (!stamp_text.empty()) {
      auto stamp = parse_stamp(stamp_text);
      if (!stamp) {
        spdlog::error("{}", stamp.error());
        return kExitBadInput;
      }
      ros2.stamp = *stamp;
    }
    spdlog::info(
        "ros2: domain {}, timeout {} s, {}, image {}, camera_info {}, poses {}, grasps {}, "
        "tf {} ({} -> {}), depth {}, camera {}",
        ros2.domain, ros2.timeout_s, transport_text(ros2.transport), ros2.image_topic,
        ros2.camera_info_topic, ros2.poses_topic, ros2.grasps_topic, tf_mode, ros2.base_frame, ros2.camera_frame,
        ros2.depth_file, ros2.camera_file);
    return run_ros2(ros2);
  } catch (const DdsError& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  }
}
