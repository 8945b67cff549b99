#include "graspd/planner/config.hpp"

#include <algorithm>
#include <initializer_list>
#include <sstream>

#include "graspd/common/config_section.hpp"

namespace graspd {

void ArmPlanningConfig::read(ConfigSection& a) {
  a.get("enabled", enabled).get("robot", robot).get("top_k", top_k)
      .get("time_budget_s", time_budget_s).get("grasp_time_budget_s", grasp_time_budget_s)
      .get("threads", threads).get("planner", planner)
      .get("motion_resolution", motion_resolution).get("cartesian_step", cartesian_step)
      .get("joint_state_max_age_s", joint_state_max_age_s)
      .get("turn_step_deg", turn_step_deg).get("max_turn_deg", max_turn_deg)
      .get("flip", flip).get("turn_ik_attempts", turn_ik_attempts)
      .get("ik_time_budget_s", ik_time_budget_s).get("ik_max_attempts", ik_max_attempts)
      .get("unseen_space", unseen_space).get("self_padding", self_padding)
      .get("shoulder_space", shoulder_space);
}

void SceneConfig::read(ConfigSection& r) {
  r.get("workspace_min", workspace_min).get("workspace_max", workspace_max).get("resolution", resolution)
      .get("max_voxels", max_voxels).get("max_range", max_range)
      .get("max_camera_jump", max_camera_jump).get("self_filter", self_filter)
      .get("self_filter_padding", self_filter_padding);
}

void PlannerConfig::read(ConfigSection& r) {
  r.get("collision_margin", collision_margin).get("object_tolerance", object_tolerance).get("sweep_step", sweep_step)
      .get("max_upward_approach_deg", max_upward_approach_deg)
      .get("publish_colliding", publish_colliding).get("unseen_space", unseen_space)
      .get("back_off", back_off).get("turn_step_deg", turn_step_deg).get("max_turn_deg", max_turn_deg)
      .get("turn_until_clear", turn_until_clear).get("turn_unseen_space", turn_unseen_space)
      .sub("support", [&](ConfigSection& s) { s.get("thickness", support.thickness).get("min_area", support.min_area); })
      .sub("arm", [&](ConfigSection& a) { arm.read(a); })
      .sub("scene", [&](ConfigSection& s) { scene.read(s); });
}

std::vector<std::string> PlannerConfig::validate() const {
  std::vector<std::string> e;
  require(e, collision_margin >= 0, "planner.collision_margin must be >= 0");
  require(e, object_tolerance >= 0 && object_tolerance <= 0.05, "planner.object_tolerance must be in [0, 0.05] m");
  require(e, sweep_step > 0, "planner.sweep_step must be > 0");
  require(e, max_upward_approach_deg >= -90 && max_upward_approach_deg <= 90,
          "planner.max_upward_approach_deg must be in [-90, 90]");
  const auto one_of = [](const std::string& v, std::initializer_list<const char*> names) {
    return std::any_of(names.begin(), names.end(), [&](const char* n) { return v == n; });
  };
  require(e, one_of(unseen_space, {"free", "contact", "avoid", "prefer"}),
          "planner.unseen_space must be 'free' (unseen counts as free), 'contact' (the visible contact must have been "
          "seen), 'avoid' (the whole approach through seen space) or 'prefer' (as avoid, then as free)");
  require(e, one_of(turn_unseen_space, {"free", "contact", "avoid"}),
          "planner.turn_unseen_space must be 'free', 'contact' or 'avoid'");
  require(e, back_off >= 0 && back_off <= 0.05, "planner.back_off must be in [0, 0.05] m");
  require(e, turn_step_deg >= 0 && turn_step_deg <= 180, "planner.turn_step_deg must be in [0, 180] (0: no turns)");
  require(e, max_turn_deg >= 0 && max_turn_deg <= 180, "planner.max_turn_deg must be in [0, 180]");
  require(e, turn_until_clear >= 1, "planner.turn_until_clear must be >= 1");
  require(e, support.thickness >= 0 && support.thickness <= 0.2, "planner.support.thickness must be in [0, 0.2] m (0: off)");
  require(e, support.min_area > 0, "planner.support.min_area must be > 0 m^2");
  for (auto& m : arm.validate()) e.push_back(std::move(m));
  for (auto& m : scene.validate()) e.push_back(std::move(m));
  return e;
}

std::vector<std::string> SceneConfig::validate() const {
  std::vector<std::string> e;
  const bool three = workspace_min.size() == 3 && workspace_max.size() == 3;
  require(e, three, "planner.scene.workspace_min and workspace_max must each be [x, y, z]");
  if (three) {
    for (size_t i = 0; i < 3; ++i) {
      require(e, workspace_min[i] < workspace_max[i],
              "planner.scene.workspace_min must be below workspace_max on every axis");
    }
  }
  require(e, resolution >= 0.002 && resolution <= 0.5, "planner.scene.resolution must be in [0.002, 0.5] m");
  require(e, max_voxels >= 1000, "planner.scene.max_voxels must be >= 1000");
  require(e, max_range > 0, "planner.scene.max_range must be > 0");
  require(e, max_camera_jump > 0, "planner.scene.max_camera_jump must be > 0");
  require(e, self_filter_padding >= 0 && self_filter_padding <= 0.5,
          "planner.scene.self_filter_padding must be in [0, 0.5] m");
  return e;
}

const std::vector<std::string>& ArmPlanningConfig::planners() {
  static const std::vector<std::string> names{"RRTConnect", "RRT", "BiTRRT", "KPIECE1", "LBKPIECE1", "PRM"};
  return names;
}

std::string ArmPlanningConfig::planner_list() {
  std::string out;
  for (const auto& name : planners()) out += (out.empty() ? "" : ", ") + name;
  return out;
}

std::vector<std::string> ArmPlanningConfig::validate() const {
  std::vector<std::string> e;
  require(e, top_k >= 1, "planner.arm.top_k must be >= 1");
  require(e, time_budget_s > 0, "planner.arm.time_budget_s must be > 0");
  require(e, grasp_time_budget_s > 0, "planner.arm.grasp_time_budget_s must be > 0");
  require(e, threads >= 1 && threads <= 64, "planner.arm.threads must be in [1, 64]");
  require(e, std::find(planners().begin(), planners().end(), planner) != planners().end(),
          "planner.arm.planner must be one of " + planner_list());
  require(e, motion_resolution > 0 && motion_resolution <= 0.05, "planner.arm.motion_resolution must be in (0, 0.05] m");
  require(e, cartesian_step > 0 && cartesian_step <= 0.05, "planner.arm.cartesian_step must be in (0, 0.05] m");
  require(e, joint_state_max_age_s > 0, "planner.arm.joint_state_max_age_s must be > 0");
  require(e, turn_step_deg >= 0 && turn_step_deg <= 180, "planner.arm.turn_step_deg must be in [0, 180] (0: no turns)");
  require(e, max_turn_deg >= 0 && max_turn_deg <= 180, "planner.arm.max_turn_deg must be in [0, 180]");
  require(e, turn_ik_attempts >= 1 && turn_ik_attempts <= 50, "planner.arm.turn_ik_attempts must be in [1, 50]");
  require(e, ik_time_budget_s > 0 && ik_time_budget_s <= 1, "planner.arm.ik_time_budget_s must be in (0, 1] s");
  require(e, ik_max_attempts >= 0 && ik_max_attempts <= 100000, "planner.arm.ik_max_attempts must be in [0, 100000]");
  require(e, unseen_space == "obstacle" || unseen_space == "free",
          "planner.arm.unseen_space must be 'obstacle' (the arm moves through space seen free) or 'free'");
  require(e, self_padding >= 0 && self_padding <= 0.5, "planner.arm.self_padding must be in [0, 0.5] m");
  require(e, shoulder_space >= 0 && shoulder_space <= 1.0, "planner.arm.shoulder_space must be in [0, 1] m");
  return e;
}

void PlannerConfig::summarize(ConfigSummary& s, bool kept_map) const {
  s.emit("collision_margin", collision_margin);
  s.emit("object_tolerance", object_tolerance);
  s.emit("max_upward_approach_deg", max_upward_approach_deg);
  s.emit("unseen_space", unseen_space);
  s.emit("back_off", back_off);
  if (turn_step_deg > 0 && !arm.enabled) {
    std::ostringstream turns;
    turns << turn_step_deg << " deg steps to " << max_turn_deg << " deg, unseen space " << turn_unseen_space;
    s.emit("turns", turns.str());
  }
  if (support.thickness > 0) {
    s.emit("support_thickness", support.thickness);
  } else {
    s.emit("supports", "off");
  }
  s.emit("arm", arm.enabled ? "true" : "false");
  if (kept_map) {
    s.emit("scene_resolution", scene.resolution);
    s.emit("scene_max_voxels", scene.max_voxels);
    s.emit("scene_max_range", scene.max_range);
    s.emit("scene_max_camera_jump", scene.max_camera_jump);
  }
  if (arm.enabled) {
    if (scene.self_filter) {
      s.emit("self_filter_padding", scene.self_filter_padding);
    } else {
      s.emit("self_filter", "off");
    }
    s.emit("arm_robot", arm.robot.empty() ? std::string("(shipped)") : arm.robot);
    s.emit("arm_top_k", arm.top_k);
    s.emit("arm_time_budget_s", arm.time_budget_s);
    s.emit("arm_planner", arm.planner);
    std::ostringstream turns;
    turns << arm.turn_step_deg << " deg steps to " << arm.max_turn_deg << " deg" << (arm.flip ? " and flipped" : "");
    s.emit("arm_turns", turns.str());
  }
}

}  // namespace graspd
