#pragma once
/// @file
/// Grasp labels of a whole scene (thesis alg. 5.2): every object's pre-sampled antipodal grasps,
/// each with its clear rotations about the closing axis; a grasp with at least one clear rotation
/// is a positive. Physics is too slow to try every label, so a random share of them also runs
/// the Simbody grasp trial, and the agreement between the geometric label and the trial's outcome
/// says how far the labels can be trusted.

#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Geometry>

#include "graspd/datagen/antipodal.hpp"
#include "graspd/datagen/hinge.hpp"
#include "graspd/sim/grasp_trial.hpp"
#include "graspd/sim/tabletop.hpp"

namespace graspd::datagen {

struct LabelConfig {
  AntipodalConfig antipodal;   ///< the pre-sampled grasps per object
  int rotations = 12;          ///< about the closing axis (30 deg apart)
  double physics_share = 0.03; ///< share of the labelled grasps also tried in the Simbody trial
  sim::TrialConfig trial;

  std::vector<std::string> validate() const;
};

struct LabelledGrasp {
  std::size_t object = 0;  ///< index into the scene's objects
  AntipodalGrasp grasp;    ///< in the object's frame
  HingeLabel hinges;

  bool positive() const { return hinges.any(); }
  /// The grasp frame of the label: its first orientation, or rotation 0 for a negative.
  Eigen::Isometry3d pose(const Eigen::Isometry3d& T_world_object, int rotations) const;
};

/// Geometric labels against the Simbody trial, on the sampled grasps.
struct PhysicsAgreement {
  int positives = 0, positives_lifted = 0;  ///< tried positives, and those the trial lifted
  int negatives = 0, negatives_lifted = 0;  ///< tried negatives (at rotation 0), and those lifted
  int overruns = 0;                         ///< trials over their budget: left out of the counts

  int tried() const { return positives + negatives; }
  PhysicsAgreement& operator+=(const PhysicsAgreement& other);
  /// Share of tried grasps whose label the trial confirms (positive lifted, negative not).
  double agreement() const;
};

struct SceneLabels {
  std::vector<LabelledGrasp> grasps;
  PhysicsAgreement physics;
  double grasps_s = 0, physics_s = 0;  ///< s of wall time: sampling and hinge checks; the physics trials
  int positives() const;
};

/// Labels every object of the scene; deterministic per seed (the object's index is mixed in for
/// its grasps). `stop`, when given, is asked before each object and each physics trial: true
/// ends the labelling early with empty labels. Throws std::invalid_argument on a bad config.
SceneLabels label_scene(const sim::TabletopScene& scene, const GripperConfig& gripper, const LabelConfig& cfg,
                        uint64_t seed, const std::function<bool()>& stop = {});
SceneLabels label_scene(const sim::DomesticScene& scene, const GripperConfig& gripper, const LabelConfig& cfg,
                        uint64_t seed, const std::function<bool()>& stop = {});

}  // namespace graspd::datagen
