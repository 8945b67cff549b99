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

/// GP-net+ (inference.proposer: gpnet).
struct GpnetConfig {
  std::string model;     ///< ONNX file from graspd-train; empty = the shipped models/gpnet.onnx
  double threshold = 0;  ///< quality a proposal needs; 0 = the model's own (chosen on validation data)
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
