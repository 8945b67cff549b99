#pragma once
/// @file
/// graspd's joint-space planning problem in OMPL's terms, for the arm planner and for comparing
/// OMPL's planners on it (ompl_comparison.cpp). Internal to graspd_planner: OMPL's headers stay
/// out of graspd's public ones.

#include <memory>
#include <string>

#include <Eigen/Core>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>

#include "graspd/planner/arm_collision.hpp"

namespace graspd::planner::internal {

/// OMPL's messages in graspd's log (its own handler prints to stdout), once per process.
void route_ompl_messages();

Eigen::VectorXd to_eigen(const ompl::base::State* s, int dof);

/// One of OMPL's geometric planners by name (ArmPlanningConfig::planners()); null for another name.
ompl::base::PlannerPtr make_planner(const std::string& name, const ompl::base::SpaceInformationPtr& si);

/// The planning group's joint space within its limits (a continuous joint: -pi..pi), states
/// checked by the world, motions by its clearance-stepped checks (OMPL's discrete checks at a
/// fixed resolution miss thin obstacles or cost thousands of checks a motion), from start to goal
/// with `planner`. Not set up yet.
std::unique_ptr<ompl::geometric::SimpleSetup> joint_space_setup(const ArmCollisionWorld& world,
                                                                const Eigen::VectorXd& start,
                                                                const Eigen::VectorXd& goal,
                                                                const std::string& planner);

}  // namespace graspd::planner::internal
