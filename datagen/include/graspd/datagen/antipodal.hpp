#pragma once
/// @file
/// Antipodal parallel-jaw grasps on an object mesh, each scored by robust force closure (thesis
/// §4.3, after Dex-Net's antipodal sampler): a contact is drawn on the surface, several closing
/// axes are drawn inside its friction cone, the jaws close along each axis onto the mesh (ray
/// casts), and the axis whose grasp stays in force closure under the most perturbations of pose and
/// friction is kept. These are the pre-sampled grasps of an object that the data generator then
/// turns about their closing axis and checks against the scene.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "graspd/common/config.hpp"
#include "graspd/sim/mesh.hpp"

namespace graspd::datagen {

struct AntipodalConfig {
  int max_grasps = 100;          ///< per object (thesis §4.3: up to 100)
  int max_contacts = 2000;       ///< surface points tried at most before giving up
  int axes_per_contact = 6;      ///< candidate closing axes per contact; the best is kept (thesis: k = 6)
  double friction = 0.5;         ///< Coulomb coefficient of the force-closure test
  int perturbations = 20;        ///< samples of the robust force-closure estimate
  double sigma_translation = 0.0025;  ///< m, std. dev. of the closing line's shift (each axis across it)
  double sigma_rotation = 0.05;       ///< rad, std. dev. of the closing axis's tilt
  double sigma_friction = 0.1;        ///< relative std. dev. of the friction coefficient
  double min_quality = 0.5;      ///< robust force closure a kept grasp needs (thesis: delta_FC = 0.5)
  double min_separation = 0.005; ///< m, kept grasps' contact pairs are at least this far apart

  /// Problems with the values, empty when usable.
  std::vector<std::string> validate() const;
};

/// A grasp by its two contacts, in the mesh frame.
struct AntipodalGrasp {
  Eigen::Vector3d contacts[2];   ///< where the jaws touch; contacts[0] is the drawn one
  Eigen::Vector3d normals[2];    ///< outward surface normals there
  Eigen::Vector3d axis;          ///< closing axis, unit, contacts[0] -> contacts[1]
  double width = 0;              ///< m between the contacts
  double quality = 0;            ///< robust force closure in [0, 1]

  Eigen::Vector3d centre() const { return 0.5 * (contacts[0] + contacts[1]); }
};

/// Whether two point contacts with friction `mu`, at `c0` and `c1` with outward normals `n0` and
/// `n1`, are in force closure: the line between them lies inside both friction cones (Nguyen 1988).
bool in_force_closure(const Eigen::Vector3d& c0, const Eigen::Vector3d& n0, const Eigen::Vector3d& c1,
                      const Eigen::Vector3d& n1, double mu);

/// Up to cfg.max_grasps grasps on `mesh` (closed, outward faces) that the open gripper can take
/// (width at most gripper.max_opening, at least gripper.min_closed_width), in force closure as
/// drawn (cfg.friction) and with quality >= cfg.min_quality, best first. Deterministic per seed. Throws std::invalid_argument on a bad config
/// or a mesh without triangles.
std::vector<AntipodalGrasp> sample_antipodal_grasps(const sim::TriangleMesh& mesh, const GripperConfig& gripper,
                                                    const AntipodalConfig& cfg, uint64_t seed);

}  // namespace graspd::datagen
