#include "graspd/inference/config.hpp"


#include "graspd/common/config_section.hpp"

namespace graspd {

void InferenceConfig::read(ConfigSection& r) {
  r.get("proposer", proposer).get("threads", threads).get("random_seed", random_seed)
      .sub("nms", [&](ConfigSection& n) {
        n.get("min_distance_px", nms.min_distance_px).get("threshold", nms.threshold)
            .get("max_proposals", nms.max_proposals);
      })
      .sub("gpnet", [&](ConfigSection& g) {
        g.get("model", gpnet.model).get("threshold", gpnet.threshold).get("far_model", gpnet.far_model).sub("refine", [&](ConfigSection& rf) {
          auto& f = gpnet.refine;
          rf.get("enabled", f.enabled).get("max_turn_deg", f.max_turn_deg).get("normal_radius", f.normal_radius)
              .get("plane_tolerance", f.plane_tolerance).get("min_points", f.min_points).get("max_plane_rms", f.max_plane_rms).get("step", f.step)
              .get("min_width", f.min_width).get("search_radius_px", f.search_radius_px)
              .get("search_step_px", f.search_step_px).get("search_distance", f.search_distance);
        });
      })
      .sub("analytic", [&](ConfigSection& s) {
        auto& a = analytic;
        s.get("sample_stride_px", a.sample_stride_px).get("normal_radius_px", a.normal_radius_px)
            .get("smoothing_px", a.smoothing_px).get("smoothing_depth_sigma", a.smoothing_depth_sigma)
            .get("max_depth_jump", a.max_depth_jump)
            .get("concavity_tolerance", a.concavity_tolerance)
            .get("friction_coefficient", a.friction_coefficient)
            .get("hinge_rotations", a.hinge_rotations)
            .get("max_approach_angle_deg", a.max_approach_angle_deg)
            .get("min_width", a.min_width).get("width_margin", a.width_margin).get("width_band", a.width_band)
            .get("contact_tolerance", a.contact_tolerance)
            .get("min_support_points", a.min_support_points)
            .get("neighbourhood_stride_px", a.neighbourhood_stride_px);
      });
}

std::vector<std::string> InferenceConfig::validate() const {
  std::vector<std::string> e;
  require(e, proposer == "gpnet" || proposer == "analytic" || proposer == "random",
          "inference.proposer must be 'gpnet', 'analytic' or 'random' (got '" + proposer + "')");
  require(e, gpnet.threshold >= 0 && gpnet.threshold <= 1, "inference.gpnet.threshold must be in [0, 1]");
  const auto& f = gpnet.refine;
  require(e, f.max_turn_deg > 0 && f.max_turn_deg <= 90, "inference.gpnet.refine.max_turn_deg must be in (0, 90]");
  require(e, f.normal_radius > 0 && f.normal_radius <= 0.05, "inference.gpnet.refine.normal_radius must be in (0, 0.05] m");
  require(e, f.plane_tolerance > 0, "inference.gpnet.refine.plane_tolerance must be > 0");
  require(e, f.min_points >= 3, "inference.gpnet.refine.min_points must be >= 3");
  require(e, f.max_plane_rms > 0, "inference.gpnet.refine.max_plane_rms must be > 0");
  require(e, f.step > 0 && f.step <= 0.02, "inference.gpnet.refine.step must be in (0, 0.02] m");
  require(e, f.min_width >= 0, "inference.gpnet.refine.min_width must be >= 0");
  require(e, f.search_radius_px >= 0 && f.search_radius_px <= 32, "inference.gpnet.refine.search_radius_px must be in [0, 32]");
  require(e, f.search_step_px >= 1, "inference.gpnet.refine.search_step_px must be >= 1");
  require(e, f.search_distance > 0, "inference.gpnet.refine.search_distance must be > 0");
  require(e, nms.min_distance_px >= 0, "inference.nms.min_distance_px must be >= 0");
  require(e, nms.threshold >= 0 && nms.threshold <= 1, "inference.nms.threshold must be in [0, 1]");
  require(e, nms.max_proposals >= 1, "inference.nms.max_proposals must be >= 1");
  const auto& a = analytic;
  require(e, a.sample_stride_px >= 1, "inference.analytic.sample_stride_px must be >= 1");
  require(e, a.normal_radius_px >= 1, "inference.analytic.normal_radius_px must be >= 1");
  require(e, a.smoothing_px >= 0 && a.smoothing_px <= 31, "inference.analytic.smoothing_px must be in [0, 31]");
  require(e, a.smoothing_depth_sigma > 0, "inference.analytic.smoothing_depth_sigma must be > 0");
  require(e, a.max_depth_jump > 0, "inference.analytic.max_depth_jump must be > 0");
  require(e, a.concavity_tolerance >= 0, "inference.analytic.concavity_tolerance must be >= 0");
  require(e, a.friction_coefficient > 0, "inference.analytic.friction_coefficient must be > 0");
  require(e, a.hinge_rotations >= 1, "inference.analytic.hinge_rotations must be >= 1");
  require(e, a.max_approach_angle_deg > 0 && a.max_approach_angle_deg <= 180,
          "inference.analytic.max_approach_angle_deg must be in (0, 180]");
  require(e, a.min_width >= 0 && a.width_margin >= 0 && a.contact_tolerance >= 0 && a.width_band >= 0,
          "inference.analytic widths and tolerances must be >= 0");
  require(e, a.min_support_points >= 1, "inference.analytic.min_support_points must be >= 1");
  require(e, a.neighbourhood_stride_px >= 1, "inference.analytic.neighbourhood_stride_px must be >= 1");
  require(e, threads >= 1 && threads <= 64, "inference.threads must be in [1, 64]");
  return e;
}

void InferenceConfig::summarize(ConfigSummary& s) const {
  s.emit("proposer", proposer);
  if (proposer == "gpnet") {
    s.emit("gpnet_model", gpnet.model.empty() ? std::string("(shipped)") : gpnet.model);
    s.emit("gpnet_far_model", !gpnet.uses_far_model() ? std::string("none")
                              : gpnet.far_model.empty() ? std::string("(shipped)") : gpnet.far_model);
    s.emit("gpnet_threshold", gpnet.threshold);
    s.emit("gpnet_refine", gpnet.refine.enabled ? "true" : "false");
  }
  s.emit("nms_min_distance_px", nms.min_distance_px);
  s.emit("nms_threshold", nms.threshold);
  s.emit("max_proposals", nms.max_proposals);
  s.emit("threads", threads);
}

}  // namespace graspd
