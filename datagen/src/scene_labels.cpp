#include "graspd/datagen/scene_labels.hpp"

#include <chrono>
#include <functional>
#include <random>
#include <stdexcept>
#include <string>

#include "graspd/sim/clearance.hpp"

namespace graspd::datagen {

std::vector<std::string> LabelConfig::validate() const {
  std::vector<std::string> errors = antipodal.validate();
  if (rotations <= 0) errors.push_back("rotations must be > 0");
  if (!(physics_share >= 0 && physics_share <= 1)) errors.push_back("physics_share must be in [0, 1]");
  if (!trial.validate()) errors.push_back("trial: invalid TrialConfig");
  return errors;
}

Eigen::Isometry3d LabelledGrasp::pose(const Eigen::Isometry3d& T_world_object, int rotations) const {
  return hinge_pose(grasp, T_world_object, positive() ? hinges.orientations.front() : 0, rotations);
}

double PhysicsAgreement::agreement() const {
  if (tried() == 0) return 0;
  return static_cast<double>(positives_lifted + negatives - negatives_lifted) / tried();
}

PhysicsAgreement& PhysicsAgreement::operator+=(const PhysicsAgreement& other) {
  positives += other.positives;
  positives_lifted += other.positives_lifted;
  negatives += other.negatives;
  negatives_lifted += other.negatives_lifted;
  overruns += other.overruns;
  return *this;
}

int SceneLabels::positives() const {
  int n = 0;
  for (const auto& g : grasps) n += g.positive();
  return n;
}

namespace {

template <typename Scene>
SceneLabels label(const Scene& scene, const GripperConfig& gripper, const LabelConfig& cfg, uint64_t seed,
                  const std::function<bool()>& stop) {
  const auto stopped = [&] { return stop && stop(); };
  if (const auto errors = cfg.validate(); !errors.empty()) {
    throw std::invalid_argument("label_scene: " + errors.front());
  }
  const auto t0 = std::chrono::steady_clock::now();
  const auto since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };
  const sim::GraspClearance clearance(scene, gripper);
  SceneLabels out;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    if (stopped()) return {};
    const Eigen::Isometry3d T = scene.objects[i].T_world_object.template cast<double>();
    // One stream per object: an object's grasps do not depend on the objects before it.
    for (const auto& g : sample_antipodal_grasps(scene.objects[i].mesh, gripper, cfg.antipodal, seed * 1000003 + i)) {
      out.grasps.push_back({i, g, label_hinges(clearance, i, g, T, cfg.rotations)});
    }
  }
  out.grasps_s = since(t0);
  const auto t1 = std::chrono::steady_clock::now();
  std::mt19937_64 rng(seed ^ 0x9e3779b97f4a7c15ULL);
  std::bernoulli_distribution sampled(cfg.physics_share);
  for (const auto& g : out.grasps) {
    if (!sampled(rng)) continue;
    if (stopped()) return {};
    const Eigen::Isometry3d T = scene.objects[g.object].T_world_object.template cast<double>();
    const sim::TrialResult r = sim::run_grasp_trial(scene, g.pose(T, cfg.rotations), g.grasp.width, gripper, cfg.trial);
    if (r.outcome == sim::TrialOutcome::Overrun) {
      ++out.physics.overruns;
      continue;
    }
    const bool lifted = r.outcome == sim::TrialOutcome::Success;
    if (g.positive()) {
      ++out.physics.positives;
      out.physics.positives_lifted += lifted;
    } else {
      ++out.physics.negatives;
      out.physics.negatives_lifted += lifted;
    }
  }
  out.physics_s = since(t1);
  return out;
}

}  // namespace

SceneLabels label_scene(const sim::TabletopScene& scene, const GripperConfig& gripper, const LabelConfig& cfg,
                        uint64_t seed, const std::function<bool()>& stop) {
  return label(scene, gripper, cfg, seed, stop);
}
SceneLabels label_scene(const sim::DomesticScene& scene, const GripperConfig& gripper, const LabelConfig& cfg,
                        uint64_t seed, const std::function<bool()>& stop) {
  return label(scene, gripper, cfg, seed, stop);
}

}  // namespace graspd::datagen
