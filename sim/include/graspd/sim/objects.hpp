#pragma once
/// @file
/// Object sets for the scenes: the procedural shapes, or a folder of meshes (YCB, BigBIRD, EGAD,
/// pybullet's objects, ...; thesis §5.2.1), each drawn at random with its scale, mass and friction.

#include <random>
#include <string>
#include <vector>

#include "graspd/common/config.hpp"
#include "graspd/sim/mesh.hpp"
#include "graspd/sim/mesh_io.hpp"
#include "graspd/sim/tabletop.hpp"

namespace graspd::sim {

/// How a catalog sizes the objects it draws. "Width" is the object's smaller horizontal extent
/// as it stands (bounding box, object frame): what a top or side grasp closes across.
enum class ObjectScaling {
  none,         ///< keep the sizes (YCB and BigBIRD in the domestic scenes, thesis §5.2.1)
  gripper_fit,  ///< width = gripper_fit_fraction x gripper_opening (EGAD scaled to the gripper, §5.2.1)
  width_range,  ///< width uniform in [width_min, width_max] (GP-net's training objects, §4.3)
};

/// "none", "gripper_fit", "width_range"; parse_object_scaling throws std::invalid_argument otherwise.
const char* to_string(ObjectScaling scaling);
ObjectScaling parse_object_scaling(const std::string& name);

/// How a catalog scales its objects and gives them mass and friction.
struct ObjectCatalogConfig {
  ObjectScaling scaling = ObjectScaling::none;
  double gripper_opening = GripperConfig{}.max_opening;  ///< m, the PAL gripper's 0.08
  double gripper_fit_fraction = 0.8;                     ///< gripper_fit: of the opening, a margin to close on
  double width_min = 0.06;                               ///< m, width_range (thesis §4.3: 6 cm)
  double width_max = 0.10;                               ///< m, width_range (thesis §4.3: 10 cm)
  /// After scaling, every object is scaled again by a factor uniform in [jitter_min, jitter_max]
  /// (thesis algorithm 5.1, line 6: s in [0.8, 1.2]).
  bool jitter = false;
  double jitter_min = 0.8;
  double jitter_max = 1.2;
  double friction_min = 0.5;  ///< static friction, uniform in [min, max]; min = max fixes it
  double friction_max = 1.0;
  double density = 400;    ///< kg/m^3, mass = density x volume where no URDF gives one
  double mass_min = 0.02;  ///< kg, the density's mass is clamped to [mass_min, mass_max]
  double mass_max = 2.0;
  /// Simbody's elastic-foundation contact needs closed meshes: from_directory uses the convex
  /// hull of an open part for contact (closed_for_contact). false: meshes as they are, for ray
  /// casting only.
  bool require_closed = true;
  /// procedural: also the kinds the training data adds where the shipped model failed (boxes lying
  /// flat, small boxes and cylinders, wide thin-walled pots with a handle); the benchmarks keep
  /// the set without them, so that their figures stay comparable.
  bool training_shapes = false;
  MeshLoadOptions mesh;  ///< how from_directory reads collision meshes (the contact geometry)
  /// Visual meshes (a URDF's <visual>) are only ray cast: Embree takes far more triangles.
  std::size_t max_visual_triangles = 200000;

  /// One message per unusable value; empty when the configuration is valid.
  std::vector<std::string> validate() const;
};

/// What ObjectCatalog::from_directory made of one entry of its folder.
struct ObjectSetEntry {
  std::string entry;  ///< the file or folder
  std::string name;   ///< the object's name
  bool usable = false;
  /// Refused: why. Usable: what was done to make it usable ("; " between steps); empty when it
  /// loaded as written.
  std::string note;
};

/// A set of objects that scenes draw from. Deterministic per rng state.
class ObjectCatalog {
 public:
  /// box, cylinder, ellipsoid, capsule, superquadric, sphere, mug, bowl, l_shape, t_shape and
  /// evolved_0 ... evolved_6, each kind equally likely (evolved: a random level and seed), at
  /// random sizes that fit the 8 cm gripper in at least one direction before config.scaling;
  /// with config.training_shapes also flat_box, small_box, small_cylinder and pot.
  /// Throws ConfigError on an invalid config.
  static ObjectCatalog procedural(const ObjectCatalogConfig& config = {});

  /// One object per entry of `dir`, in name order: a mesh file (.obj, .stl, .ply) named after its
  /// stem, or a folder named after itself holding either one mesh file (and optionally a .urdf for
  /// the mass) or, as pybullet's and YCB's objects are published, a .urdf naming its meshes. From
  /// the URDF's link: the <collision> geometry is the contact mesh (a mesh of several parts, as a
  /// convex decomposition is, is that many convex pieces of one body), the <visual> geometry what
  /// the camera sees, each with its <origin> and mesh scale (boxes, cylinders and spheres too);
  /// the links' <inertial><mass> summed give the mass, pybullet's <contact><lateral_friction> the
  /// friction. Object frame: the collision mesh's bounding-box centre. An open contact mesh gets
  /// the convex hull of its open parts (closed_for_contact). Entries starting with '.' are skipped.
  /// An entry that cannot be made usable (unreadable, flat or oversized mesh, bad URDF, several
  /// meshes and no URDF, other files) is left out and reported (report()); throws ConfigError
  /// when no entry is usable (with every reason), `dir` is not a folder, or the config is invalid.
  static ObjectCatalog from_directory(const std::string& dir, const ObjectCatalogConfig& config = {});

  /// A random object: shape name, mesh (scaled, object frame at its bounding-box centre), its
  /// visual mesh where it has one, mass (URDF mass x scale^3, else density x volume, clamped) and
  /// friction (the URDF's, else uniform in the config's range); id 0, identity pose.
  SceneObject draw(std::mt19937_64& rng) const;

  /// The shape names draw() can return.
  std::vector<std::string> names() const;
  const ObjectCatalogConfig& config() const { return config_; }
  /// from_directory: per entry of the folder, in name order, whether it is used and what was done.
  const std::vector<ObjectSetEntry>& report() const { return report_; }

 private:
  struct Entry {
    std::string name;
    TriangleMesh mesh;    ///< contact geometry, every part closed
    TriangleMesh visual;  ///< what the camera sees (same frame); empty: mesh
    double mass = 0;      ///< kg from a URDF; 0 = density x volume
    double friction = 0;  ///< from a URDF; 0 = uniform in [friction_min, friction_max]
  };
  explicit ObjectCatalog(const ObjectCatalogConfig& config);

  ObjectCatalogConfig config_;
  std::vector<Entry> entries_;  ///< empty: procedural
  std::vector<ObjectSetEntry> report_;

  /// The object of one folder entry; throws ConfigError (the reason) when it is unusable.
  Entry load_entry(const std::string& path, std::string& note) const;
};

}  // namespace graspd::sim
