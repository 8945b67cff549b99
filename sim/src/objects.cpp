#include "graspd/sim/objects.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <utility>

#include <urdf_parser/urdf_parser.h>

namespace graspd::sim {
namespace {

namespace fs = std::filesystem;

struct Shape {
  std::string name;
  TriangleMesh mesh;
};

/// One of the procedural kinds at a random size; every one fits the 8 cm gripper somewhere.
Shape procedural_shape(std::mt19937_64& rng) {
  // Coarse tessellation: the elastic-foundation contact of the grasp trials costs per triangle
  // (a 1,472-triangle ellipsoid took up to 65 s per trial, 288 triangles stay well under 1 s).
  constexpr int kRings = 10, kSegments = 16;
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  const auto range = [&](float lo, float hi) { return lo + (hi - lo) * u01(rng); };
  switch (std::uniform_int_distribution<int>(0, 10)(rng)) {
    case 0:
      return {"box", make_box({range(0.03f, 0.07f), range(0.03f, 0.10f), range(0.04f, 0.14f)})};
    case 1:
      return {"cylinder", make_cylinder(range(0.02f, 0.035f), range(0.05f, 0.14f), kSegments)};
    case 2:
      return {"ellipsoid",
              make_ellipsoid({range(0.02f, 0.035f), range(0.02f, 0.035f), range(0.02f, 0.05f)}, kRings, kSegments)};
    case 3:
      return {"capsule", make_capsule(range(0.015f, 0.03f), range(0.02f, 0.08f), kRings / 2, kSegments)};
    case 4: {
      const Eigen::Vector3f axes(range(0.02f, 0.035f), range(0.02f, 0.035f), range(0.025f, 0.06f));
      return {"superquadric", make_superquadric(axes, range(0.3f, 1.2f), range(0.3f, 1.2f), kRings, kSegments)};
    }
    case 5: {
      const float r = range(0.02f, 0.035f);
      return {"sphere", make_ellipsoid({r, r, r}, kRings, kSegments)};
    }
    case 6: {  // the rim and the handle fit the gripper even where the body does not
      const float radius = range(0.03f, 0.04f), height = range(0.07f, 0.11f), wall = range(0.004f, 0.006f);
      return {"mug", make_mug(radius, height, wall, range(0.006f, 0.01f), range(0.018f, 0.028f))};
    }
    case 7: {  // grasped at the rim
      const float radius = range(0.045f, 0.07f), wall = range(0.005f, 0.008f);
      return {"bowl", make_bowl(radius, radius - wall + range(0.5f, 1.0f) * wall, wall)};
    }
    case 8:
      return {"l_shape",
              make_l_shape({range(0.06f, 0.14f), range(0.06f, 0.14f)}, range(0.02f, 0.04f), range(0.015f, 0.04f))};
    case 9:
      return {"t_shape",
              make_t_shape({range(0.06f, 0.14f), range(0.06f, 0.12f)}, range(0.02f, 0.04f), range(0.015f, 0.04f))};
    default: {
      const int level = std::uniform_int_distribution<int>(0, kMaxEvolvedComplexity)(rng);
      const uint64_t seed = rng();
      return {"evolved_" + std::to_string(level), make_evolved(level, seed, range(0.05f, 0.085f))};
    }
  }
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool is_mesh_file(const fs::path& p) {
  const std::string ext = lower(p.extension().string());
  return ext == ".obj" || ext == ".stl" || ext == ".ply";
}

ConfigError entry_error(const fs::path& entry, const std::string& what) {
  return ConfigError("object catalog: " + entry.string() + ": " + what);
}

/// The summed <inertial><mass> of the URDF's links; 0 when none has one.
double urdf_mass(const fs::path& urdf, const fs::path& entry) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(urdf.string());
  if (!model) throw entry_error(entry, "cannot parse " + urdf.filename().string() + " (urdfdom says why above)");
  double mass = 0;
  for (const auto& [name, link] : model->links_) {
    if (!link->inertial) continue;
    if (!(link->inertial->mass > 0)) {
      throw entry_error(entry, urdf.filename().string() + ": link '" + name + "' has a mass that is not positive");
    }
    mass += link->inertial->mass;
  }
  return mass;
}

void throw_if_invalid(const ObjectCatalogConfig& config) {
  const auto problems = config.validate();
  if (problems.empty()) return;
  std::string what = "object catalog config:";
  for (const auto& p : problems) what += " " + p + ";";
  throw ConfigError(what);
}

}  // namespace

const char* to_string(ObjectScaling scaling) {
  switch (scaling) {
    case ObjectScaling::none: return "none";
    case ObjectScaling::gripper_fit: return "gripper_fit";
    case ObjectScaling::width_range: return "width_range";
  }
  return "none";
}

ObjectScaling parse_object_scaling(const std::string& name) {
  for (const ObjectScaling s : {ObjectScaling::none, ObjectScaling::gripper_fit, ObjectScaling::width_range}) {
    if (name == to_string(s)) return s;
  }
  throw std::invalid_argument("unknown object scaling '" + name + "' (none, gripper_fit or width_range)");
}

std::vector<std::string> ObjectCatalogConfig::validate() const {
  std::vector<std::string> problems;
  const auto range = [&](double lo, double hi, const char* name) {
    if (!(std::isfinite(lo) && std::isfinite(hi) && lo > 0 && lo <= hi)) {
      problems.push_back(std::string(name) + " needs 0 < min <= max");
    }
  };
  if (!(gripper_opening > 0)) problems.emplace_back("gripper_opening must be positive");
  if (!(gripper_fit_fraction > 0 && gripper_fit_fraction <= 1)) {
    problems.emplace_back("gripper_fit_fraction must be in (0, 1]");
  }
  range(width_min, width_max, "width_min/width_max");
  range(jitter_min, jitter_max, "jitter_min/jitter_max");
  if (!(std::isfinite(friction_max) && friction_min >= 0 && friction_min <= friction_max)) {
    problems.emplace_back("friction_min/friction_max need 0 <= min <= max");
  }
  if (!(density > 0 && std::isfinite(density))) problems.emplace_back("density must be positive");
  range(mass_min, mass_max, "mass_min/mass_max");
  if (mesh.max_triangles == 0) problems.emplace_back("mesh.max_triangles must be positive");
  if (!(mesh.unit > 0)) problems.emplace_back("mesh.unit must be positive");
  return problems;
}

ObjectCatalog::ObjectCatalog(const ObjectCatalogConfig& config) : config_(config) { throw_if_invalid(config_); }

ObjectCatalog ObjectCatalog::procedural(const ObjectCatalogConfig& config) { return ObjectCatalog(config); }

ObjectCatalog ObjectCatalog::from_directory(const std::string& dir, const ObjectCatalogConfig& config) {
  ObjectCatalog catalog(config);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw ConfigError("object catalog: " + dir + " is not a folder");
  std::vector<fs::path> entries;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().filename().string().front() != '.') entries.push_back(e.path());
  }
  std::sort(entries.begin(), entries.end());
  for (const auto& entry : entries) {
    fs::path mesh_file, urdf_file;
    if (fs::is_directory(entry)) {
      for (const auto& f : fs::directory_iterator(entry)) {
        const bool mesh = is_mesh_file(f.path()), urdf = lower(f.path().extension().string()) == ".urdf";
        if (!mesh && !urdf) continue;  // textures, .mtl, ...
        fs::path& slot = mesh ? mesh_file : urdf_file;
        if (!slot.empty()) {
          throw entry_error(entry, mesh ? "holds more than one mesh file" : "holds more than one .urdf");
        }
        slot = f.path();
      }
      if (mesh_file.empty()) throw entry_error(entry, "holds no mesh file (.obj, .stl, .ply)");
    } else if (is_mesh_file(entry)) {
      mesh_file = entry;
    } else {
      throw entry_error(entry, "neither a mesh file (.obj, .stl, .ply) nor a folder");
    }
    Entry e;
    e.name = fs::is_directory(entry) ? entry.filename().string() : entry.stem().string();
    for (const auto& other : catalog.entries_) {
      if (other.name == e.name) throw entry_error(entry, "a second object named '" + e.name + "'");
    }
    try {
      e.mesh = load_mesh(mesh_file.string(), config.mesh);
    } catch (const std::runtime_error& error) {
      throw entry_error(entry, error.what());
    }
    if (config.require_closed && !e.mesh.is_closed()) {
      throw entry_error(entry,
                        "the mesh is not closed (every edge in two faces, opposite ways), as the grasp "
                        "trials' contact needs; repair it, or set require_closed = false for ray casting only");
    }
    if (!urdf_file.empty()) e.mass = urdf_mass(urdf_file, entry);
    catalog.entries_.push_back(std::move(e));
  }
  if (catalog.entries_.empty()) throw ConfigError("object catalog: " + dir + " holds no objects");
  return catalog;
}

SceneObject ObjectCatalog::draw(std::mt19937_64& rng) const {
  Shape shape;
  double given_mass = 0;  // kg, from a URDF
  if (entries_.empty()) {
    shape = procedural_shape(rng);
  } else {
    const Entry& e = entries_[std::uniform_int_distribution<size_t>(0, entries_.size() - 1)(rng)];
    shape = {e.name, e.mesh};
    given_mass = e.mass;
  }
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const auto range = [&](double lo, double hi) { return lo + (hi - lo) * u01(rng); };
  const Eigen::Vector3f size = shape.mesh.bounds().sizes();
  const double width = std::min(size.x(), size.y());
  double scale = 1;
  switch (config_.scaling) {
    case ObjectScaling::none:
      break;
    case ObjectScaling::gripper_fit:
      scale = config_.gripper_fit_fraction * config_.gripper_opening / width;
      break;
    case ObjectScaling::width_range:
      scale = range(config_.width_min, config_.width_max) / width;
      break;
  }
  if (config_.jitter) scale *= range(config_.jitter_min, config_.jitter_max);

  SceneObject o;
  o.shape = std::move(shape.name);
  o.mesh = scale == 1 ? std::move(shape.mesh) : shape.mesh.scaled(static_cast<float>(scale));
  o.mass = given_mass > 0 ? given_mass * scale * scale * scale
                          : std::clamp(config_.density * o.mesh.volume(), config_.mass_min, config_.mass_max);
  o.friction = range(config_.friction_min, config_.friction_max);
  return o;
}

std::vector<std::string> ObjectCatalog::names() const {
  std::vector<std::string> names;
  if (entries_.empty()) {
    names = {"box", "cylinder", "ellipsoid", "capsule", "superquadric", "sphere", "mug", "bowl", "l_shape", "t_shape"};
    for (int level = 0; level <= kMaxEvolvedComplexity; ++level) names.push_back("evolved_" + std::to_string(level));
  }
  for (const auto& e : entries_) names.push_back(e.name);
  return names;
}

}  // namespace graspd::sim
