#include "graspd/planner/arm_plan_wire.hpp"

namespace graspd::planner {

graspd_v1_ArmPlanStatus to_wire(ArmPlanStatus status) {
  switch (status) {
    case ArmPlanStatus::Planned: return graspd_v1_ARM_PLANNED;
    case ArmPlanStatus::StartInvalid: return graspd_v1_ARM_START_INVALID;
    case ArmPlanStatus::OutOfReach: return graspd_v1_ARM_OUT_OF_REACH;
    case ArmPlanStatus::NoIk: return graspd_v1_ARM_NO_IK;
    case ArmPlanStatus::GraspCollides: return graspd_v1_ARM_GRASP_COLLIDES;
    case ArmPlanStatus::ApproachBlocked: return graspd_v1_ARM_APPROACH_BLOCKED;
    case ArmPlanStatus::LiftBlocked: return graspd_v1_ARM_LIFT_BLOCKED;
    case ArmPlanStatus::NoPath: break;
  }
  return graspd_v1_ARM_NO_PATH;
}

void ArmPlanSample::lend(graspd_v1_JointTrajectory& out, Trajectory& storage, const kinematics::JointTrajectory& t) {
  wire::lend(out.joint_names, name_pointers_);
  storage.positions.reserve(t.points.size());
  storage.velocities.reserve(t.points.size());
  for (const auto& p : t.points) {
    storage.positions.emplace_back(p.position.data(), p.position.data() + p.position.size());
    storage.velocities.emplace_back(p.velocity.data(), p.velocity.data() + p.velocity.size());
  }
  storage.points.resize(t.points.size());
  for (size_t i = 0; i < t.points.size(); ++i) {
    storage.points[i].time_from_start = t.points[i].time;
    wire::lend(storage.points[i].positions, storage.positions[i]);
    wire::lend(storage.points[i].velocities, storage.velocities[i]);
  }
  wire::lend(out.points, storage.points);
}

ArmPlanSample::ArmPlanSample(uint64_t request_id, const graspd_v1_FrameHeader& header, const std::string& robot,
                             const std::vector<std::string>& joint_names, const Eigen::VectorXd& start,
                             const std::vector<std::optional<ArmPlan>>& plans)
    : robot_(robot), names_(joint_names), start_(start.data(), start.data() + start.size()) {
  for (const std::string& n : names_) name_pointers_.push_back(wire::lend(n));
  size_t n = 0;
  for (const auto& p : plans) n += p.has_value();
  // Every vector sized before anything points into it.
  reasons_.reserve(n);
  trajectories_.resize(n);
  plans_.resize(n);
  size_t k = 0;
  for (size_t i = 0; i < plans.size(); ++i) {
    if (!plans[i]) continue;
    const ArmPlan& p = *plans[i];
    graspd_v1_ArmPlan& w = plans_[k];
    w.grasp_index = static_cast<uint32_t>(i);
    w.status = to_wire(p.status);
    reasons_.push_back(p.reason);
    w.reason = wire::lend(reasons_.back());
    w.planning_ms = 1e3 * p.planning_time_s;
    lend(w.to_pregrasp, trajectories_[k][0], p.to_pregrasp);
    lend(w.approach, trajectories_[k][1], p.approach);
    lend(w.lift, trajectories_[k][2], p.lift);
    ++k;
  }
  sample_.header = header;
  sample_.request_id = request_id;
  sample_.robot = wire::lend(robot_);
  wire::lend(sample_.joint_names, name_pointers_);
  wire::lend(sample_.start, start_);
  wire::lend(sample_.plans, plans_);
}

}  // namespace graspd::planner
