#pragma once
/// @file
/// The graspd client library: connect to a domain, send a depth frame and wait for its result,
/// watch results, read the service status. It knows the IDL and nothing of the workers.

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <tl/expected.hpp>

#include "graspd/formats/frame.hpp"
#include "graspd/formats/result.hpp"
#include "graspd/formats/status.hpp"

namespace octomap {
class OcTree;
}

namespace graspd::client {

class Client {
 public:
  /// Joins `domain_id` (config_xml: Cyclone XML; empty = graspd's built-in loopback config) and
  /// talks to the graspd of `service` there ("" = the unnamed service; graspd --service).
  /// @throws dds::Error when `service` is not a valid service name
  explicit Client(uint32_t domain_id, const std::string& config_xml = "", const std::string& service = "");
  ~Client();
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;

  /// Waits until a daemon reports ready and both our endpoints are matched with it.
  tl::expected<formats::StatusInfo, std::string> wait_ready(std::chrono::duration<double> timeout);
  /// Publishes the robot's joint positions (graspd/v1/joint_state): with the service's arm planning
  /// on, the arm is planned from the newest one when it names every joint of its planning group
  /// and is fresh (planner.arm.joint_state_max_age_s), else from the home posture.
  /// @throws std::invalid_argument when names and positions differ in number
  void send_joint_state(const std::vector<std::string>& names, const std::vector<double>& positions);
  /// Sends a frame without waiting; returns its request id.
  /// @throws std::runtime_error when Cyclone cannot publish it: this client's writer already holds
  ///         4 MiB (about six frames) that graspd has not acknowledged, and graspd acknowledged
  ///         none of them for a second (dds.hpp, Qos::Reliable). The frame was not sent.
  uint64_t send(const formats::DepthRequest& request);
  /// Sends a frame under a request id of another client's (reserve_request_id) and returns it:
  /// a camera publishing on behalf of that client, which then waits for the result.
  /// @throws std::runtime_error as send above
  uint64_t send(const formats::DepthRequest& request, uint64_t request_id);
  /// A request id of this client's sequence for a frame someone else sends (see send above);
  /// wait_result accepts it like one of its own.
  uint64_t reserve_request_id();
  /// Waits for the result of a request sent with send().
  tl::expected<formats::Result, std::string> wait_result(uint64_t request_id, std::chrono::duration<double> timeout);
  /// wait_ready, send, wait_result, within one timeout. The error string is for the user (a frame
  /// send could not publish is one too: request never throws for it).
  tl::expected<formats::Result, std::string> request(const formats::DepthRequest& request, std::chrono::duration<double> timeout);
  /// Why request() got no answer from graspd, in the terms of a result's status.
  struct NoAnswer {
    std::string status;      ///< "unavailable" (graspd not ready, or the frame not sent) or "timeout"
    std::string message;     ///< for the user
    uint64_t request_id = 0; ///< the frame's, when it was sent
  };
  /// request(), with the reason there is no answer as a status.
  tl::expected<formats::Result, NoAnswer> request_or_why(const formats::DepthRequest& request, std::chrono::duration<double> timeout);
  /// The latest service status, waiting up to the timeout for one; with `fresh`, one published
  /// after this call began (the daemon publishes every service.status_period_s).
  tl::expected<formats::StatusInfo, std::string> status(std::chrono::duration<double> timeout, bool fresh = false);
  /// Calls fn for every result published (any client's) until fn returns false or stop() is true.
  void watch(const std::function<bool(const formats::Result&)>& fn, const std::function<bool()>& stop);
  /// Asks graspd about the maps it keeps over each stream's frames (graspd/v2/map_request): their
  /// status, to clear one (`stream_id` "": every stream's), or to save one. The error says why
  /// graspd did not do it (no map of that stream, no planner running) or that no answer came.
  tl::expected<formats::MapAnswer, std::string> map(formats::MapAction action, const std::string& stream_id,
                                           std::chrono::duration<double> timeout);
  /// One stream's kept map as an OctoMap (map(formats::MapAction::Save), read_octree): for the overlay.
  tl::expected<std::unique_ptr<octomap::OcTree>, std::string> saved_map(const std::string& stream_id,
                                                                        std::chrono::duration<double> timeout);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspd::client
