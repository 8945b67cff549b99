#pragma once
/// @file
/// The inference worker's configuration: the `inference:` section of graspd's YAML (the proposer,
/// non-maximum suppression, GP-net+ and the analytic proposer).

#include <cstdint>
#include <string>
#include <vector>

namespace graspd {

class ConfigSection;
class ConfigSummary;

struct NmsConfig {
  double min_distance_px = 4;  ///< thesis §5.3
  double threshold = 0.29;     ///< acceptance threshold on the confidence (thesis §5.3)
  /// Proposals handed to the planner, best first. 20: GP-net+'s best few often collide in the
  /// planner's map, and the 11th to 20th cleared 4 more objects of 30 (docs/benchmarks.md).
  int max_proposals = 20;
};

/// The analytic antipodal proposer (inference/analytic_proposer.hpp).
struct AnalyticConfig {
  int sample_stride_px = 6;            ///< contact candidates on this pixel grid
  /// Bilateral filter diameter before normals (0 = off). On by default: every real sensor's depth
  /// is noisy, and without it the analytic proposer finds little on it (docs/benchmarks.md).
  int smoothing_px = 5;
  double smoothing_depth_sigma = 0.01; ///< m, the filter's range sigma
  int normal_radius_px = 3;            ///< central differences over +-r px
  double max_depth_jump = 0.01;        ///< m, a larger jump inside the normal stencil = an edge
  double concavity_tolerance = 0.1;    ///< convex segments split where (n_q - n_p).(q - p) < -tol |q - p|
  double friction_coefficient = 0.5;   ///< antipodal test (friction cone half-angle atan(mu))
  int hinge_rotations = 12;            ///< approach directions about the closing axis (thesis §4.3)
  double max_approach_angle_deg = 80;  ///< approach vs. the camera ray to the contact
  double min_width = 0.01;             ///< m, thinner = noise on a surface, not an object
  double width_margin = 0.005;         ///< m, free space wanted beyond each contact
  double width_band = 0.015;           ///< m beside the fingers where the far side's extent is read
  double contact_tolerance = 0.003;    ///< m, points this close to the finger pad count as contact
  int min_support_points = 6;          ///< observed points between the fingers
  int neighbourhood_stride_px = 4;     ///< pixel stride when gathering points near a contact (coarse pass;
                                       ///< the best are evaluated again at every pixel)
};

/// GP-net+'s grasps refined against the depth they came from (inference/refinement.hpp).
struct RefineConfig {
  bool enabled = false;
  /// deg: a grasp whose closing axis the surface would turn farther is dropped (the network and
  /// the depth disagree about what it grasps).
  double max_turn_deg = 45;
  double normal_radius = 0.006;    ///< m around the visible contact the surface is fitted over
  double plane_tolerance = 0.002;  ///< m: readings farther from the plane are another surface (also the
                                   ///< depth's noise allowed when looking for the far side)
  int min_points = 8;              ///< readings the surface needs
  double max_plane_rms = 0.0005;   ///< m: a fit whose readings lie farther from it on average is no plane
  double step = 0.002;             ///< m between the points looked at along the closing axis
  double min_width = 0.005;        ///< m: free space seen nearer behind the contact drops the grasp
  /// The contact is looked for within this many pixels of the network's (its head's resolution),
  /// every search_step_px, no farther than search_distance (m) from it: the point whose surface is
  /// square to the network's closing axis.
  int search_radius_px = 6;
  int search_step_px = 2;
  double search_distance = 0.01;
};

/// GP-net+ (inference.proposer: gpnet).
struct GpnetConfig {
  std::string model;     ///< ONNX file from graspd-train; empty = the shipped models/gpnet.onnx
  double threshold = 0;  ///< quality a proposal needs; 0 = the model's own (chosen on validation data)
  /// ONNX file of a model trained to a farther depth range: readings beyond `model`'s range, and
  /// within its own, are scored by it. Empty: the shipped models/gpnet_far.onnx where `model` is
  /// the shipped one too, else none; "none": none.
  std::string far_model;
  RefineConfig refine;

  /// Whether a far model is used: far_model names one, or is empty beside the shipped model.
  bool uses_far_model() const { return far_model != "none" && (!far_model.empty() || model.empty()); }
};

struct InferenceConfig {
  std::string proposer = "gpnet";  ///< "gpnet" (GP-net+, the shipped model), "analytic" or "random"
  uint64_t random_seed = 1;           ///< seed of the "random" proposer
  NmsConfig nms;
  AnalyticConfig analytic;
  GpnetConfig gpnet;
  int threads = 2;  ///< the analytic proposer's OpenMP threads; OpenCV's (GP-net+'s forward) with gpnet

  /// Reads its section of the YAML over the defaults (load_config; unknown keys are errors).
  void read(ConfigSection& section);
  /// Its part of the start-up log line (Config::summary).
  void summarize(ConfigSummary& summary) const;
  std::vector<std::string> validate() const;
};

}  // namespace graspd
