#pragma once
/// @file
/// An answer's arm plans as the wire's ArmPlanResult (idl/graspd.idl): a sample that borrows the
/// memory of this holder, which must outlive the write.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "graspd/common/wire.hpp"
#include "graspd/planner/arm_planner.hpp"

namespace graspd::planner {

class ArmPlanSample {
 public:
  /// plans[i] belongs to grasp i of the answer; grasps without a plan are left out.
  ArmPlanSample(uint64_t request_id, const graspd_v1_FrameHeader& header, const std::string& robot,
                const std::vector<std::string>& joint_names, const Eigen::VectorXd& start,
                const std::vector<std::optional<ArmPlan>>& plans);
  ArmPlanSample(const ArmPlanSample&) = delete;
  ArmPlanSample& operator=(const ArmPlanSample&) = delete;

  const graspd_v1_ArmPlanResult& sample() const { return sample_; }

 private:
  struct Trajectory {
    std::vector<std::vector<double>> positions, velocities;
    std::vector<graspd_v1_TrajectoryPoint> points;
  };
  void lend(graspd_v1_JointTrajectory& out, Trajectory& storage, const kinematics::JointTrajectory& t);

  std::string robot_;
  std::vector<std::string> names_;
  std::vector<char*> name_pointers_;
  std::vector<double> start_;
  std::vector<std::string> reasons_;
  std::vector<std::array<Trajectory, 3>> trajectories_;
  std::vector<graspd_v1_ArmPlan> plans_;
  graspd_v1_ArmPlanResult sample_{};
};

/// The wire's status of a plan.
graspd_v1_ArmPlanStatus to_wire(ArmPlanStatus status);

}  // namespace graspd::planner
