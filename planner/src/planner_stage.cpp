#include "graspd/planner/planner_stage.hpp"

namespace graspd::planner {

PlannerStage::PlannerStage(const GripperConfig& gripper, const PlannerConfig& planner)
    : checker_(gripper, planner), config_(planner) {}

Plan PlannerStage::plan(const octomap::OcTree& map, std::vector<GraspProposal> candidates) const {
  Plan out;
  std::vector<GraspProposal> colliding;
  for (auto& g : candidates) {
    const GraspCheck outcome = checker_.check(map, g);
    g.collision_free = outcome == GraspCheck::Clear;
    if (g.collision_free) {
      out.grasps.push_back(g);
    } else {
      ++out.rejected[outcome];
      if (config_.publish_colliding) colliding.push_back(g);
    }
  }
  out.clear = out.grasps.size();
  out.grasps.insert(out.grasps.end(), colliding.begin(), colliding.end());
  return out;
}

}  // namespace graspd::planner
