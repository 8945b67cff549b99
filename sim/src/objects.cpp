#include "graspd/sim/objects.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <utility>

#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

namespace graspd::sim {
namespace {

namespace fs = std::filesystem;

struct Shape {
  std::string name;
  TriangleMesh mesh;
};

/// One of the procedural kinds at a random size; every one fits the 8 cm gripper somewhere. With
/// `training`, also the kinds only the training data draws (ObjectCatalogConfig::training_shapes).
Shape procedural_shape(std::mt19937_64& rng, bool training) {
  // Coarse tessellation: the elastic-foundation contact of the grasp trials costs per triangle
  // (a 1,472-triangle ellipsoid took up to 65 s per trial, 288 triangles stay well under 1 s).
  constexpr int kRings = 10, kSegments = 16;
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  const auto range = [&](float lo, float hi) { return lo + (hi - lo) * u01(rng); };
  switch (std::uniform_int_distribution<int>(0, training ? 14 : 10)(rng)) {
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
    case 10: {
      const int level = std::uniform_int_distribution<int>(0, kMaxEvolvedComplexity)(rng);
      const uint64_t seed = rng();
      return {"evolved_" + std::to_string(level), make_evolved(level, seed, range(0.05f, 0.085f))};
    }
    case 11:  // lies flat: grasped across its thickness from the side, or across its width from above
      return {"flat_box", make_box({range(0.06f, 0.16f), range(0.04f, 0.10f), range(0.012f, 0.035f)})};
    case 12:  // a few pixels from a far camera
      return {"small_box", make_box({range(0.015f, 0.03f), range(0.015f, 0.03f), range(0.015f, 0.04f)})};
    case 13:
      return {"small_cylinder", make_cylinder(range(0.008f, 0.015f), range(0.02f, 0.06f), kSegments)};
    default: {  // a wide pot: its thin wall at the rim and its handle fit the gripper, its body does not
      const float radius = range(0.045f, 0.06f), height = range(0.05f, 0.08f), wall = range(0.003f, 0.005f);
      return {"pot", make_mug(radius, height, wall, range(0.005f, 0.008f), range(0.025f, 0.04f))};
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

/// The summed <inertial><mass> of the URDF's links; 0 when none has one.
double urdf_mass(const urdf::ModelInterface& model, const fs::path& urdf) {
  double mass = 0;
  for (const auto& [name, link] : model.links_) {
    if (!link->inertial) continue;
    if (!(link->inertial->mass > 0)) {
      throw ConfigError(urdf.filename().string() + ": link '" + name + "' has a mass that is not positive");
    }
    mass += link->inertial->mass;
  }
  return mass;
}

/// pybullet's friction extension, <link><contact><lateral_friction value=".."/></contact></link>,
/// which urdfdom does not read; 0 when the link has none.
double urdf_lateral_friction(const fs::path& urdf, const std::string& link_name) {
  TiXmlDocument doc(urdf.string());
  if (!doc.LoadFile() || doc.RootElement() == nullptr) return 0;
  for (const TiXmlElement* link = doc.RootElement()->FirstChildElement("link"); link != nullptr;
       link = link->NextSiblingElement("link")) {
    const char* name = link->Attribute("name");
    if (name == nullptr || link_name != name) continue;
    const TiXmlElement* contact = link->FirstChildElement("contact");
    const TiXmlElement* friction = contact ? contact->FirstChildElement("lateral_friction") : nullptr;
    double value = 0;
    if (friction == nullptr || friction->QueryDoubleAttribute("value", &value) != TIXML_SUCCESS) return 0;
    if (!(value > 0 && std::isfinite(value))) {
      throw ConfigError(urdf.filename().string() + ": link '" + link_name + "': lateral_friction " +
                        std::to_string(value) + " is not positive");
    }
    return value;
  }
  return 0;
}

/// The file a URDF's <mesh filename> names: relative to the URDF's folder; package:// and
/// file:// prefixes as ROS and pybullet write them (a package's path is looked up in the folder).
fs::path urdf_mesh_path(const std::string& filename, const fs::path& folder) {
  std::string name = filename;
  for (const std::string prefix : {"file://", "package://"}) {
    if (name.rfind(prefix, 0) != 0) continue;
    name = name.substr(prefix.size());
    if (prefix == "package://") {
      const fs::path in_package = fs::path(name).lexically_relative(*fs::path(name).begin());
      if (fs::exists(folder / in_package)) return folder / in_package;
      return folder / fs::path(name).filename();
    }
  }
  const fs::path p(name);
  return p.is_absolute() ? p : folder / p;
}

Eigen::Isometry3f to_eigen(const urdf::Pose& pose) {
  Eigen::Isometry3f T = Eigen::Isometry3f::Identity();
  T.linear() = Eigen::Quaternionf(static_cast<float>(pose.rotation.w), static_cast<float>(pose.rotation.x),
                                  static_cast<float>(pose.rotation.y), static_cast<float>(pose.rotation.z))
                   .normalized()
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3f(static_cast<float>(pose.position.x), static_cast<float>(pose.position.y),
                                    static_cast<float>(pose.position.z));
  return T;
}

/// One <collision> or <visual> geometry in the link frame: its mesh file (scaled) or primitive,
/// moved by its origin.
TriangleMesh urdf_geometry(const urdf::GeometrySharedPtr& geometry, const urdf::Pose& origin, const fs::path& urdf,
                           MeshLoadOptions options) {
  if (!geometry) throw ConfigError(urdf.filename().string() + ": an element without geometry");
  // Coarse primitives, as the procedural shapes: contact costs per triangle.
  constexpr int kRings = 10, kSegments = 16;
  TriangleMesh m;
  switch (geometry->type) {
    case urdf::Geometry::MESH: {
      const auto& mesh = static_cast<const urdf::Mesh&>(*geometry);
      const fs::path file = urdf_mesh_path(mesh.filename, urdf.parent_path());
      if (!fs::exists(file)) {
        throw ConfigError(urdf.filename().string() + " names " + mesh.filename + ", which is not there");
      }
      options.centre = false;
      try {
        m = load_mesh(file.string(), options);
      } catch (const std::runtime_error& e) {
        throw ConfigError(e.what());
      }
      const Eigen::Vector3f scale(static_cast<float>(mesh.scale.x), static_cast<float>(mesh.scale.y),
                                  static_cast<float>(mesh.scale.z));
      if (!(scale.minCoeff() > 0)) throw ConfigError(urdf.filename().string() + ": a mesh scale is not positive");
      for (auto& v : m.vertices) v = v.cwiseProduct(scale);
      if (scale.prod() < 0) {
        for (auto& t : m.triangles) std::swap(t[1], t[2]);
      }
      break;
    }
    case urdf::Geometry::BOX: {
      const auto& box = static_cast<const urdf::Box&>(*geometry);
      m = make_box(Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z).cast<float>());
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(*geometry);
      m = make_cylinder(static_cast<float>(c.radius), static_cast<float>(c.length), kSegments);
      break;
    }
    case urdf::Geometry::SPHERE: {
      const float r = static_cast<float>(static_cast<const urdf::Sphere&>(*geometry).radius);
      m = make_ellipsoid({r, r, r}, kRings, kSegments);
      break;
    }
  }
  return m.transformed(to_eigen(origin));
}

/// What a URDF gives an object, in its link frame.
struct UrdfObject {
  TriangleMesh collision, visual;
  double mass = 0, friction = 0;
  std::vector<std::string> collision_files;  ///< for the report
  std::string visual_problem;                ///< why the <visual> geometry is not used; empty: it is
};

UrdfObject read_urdf(const fs::path& urdf, const ObjectCatalogConfig& config) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(urdf.string());
  if (!model) throw ConfigError("cannot parse " + urdf.filename().string() + " (urdfdom says why above)");
  UrdfObject out;
  out.mass = urdf_mass(*model, urdf);
  urdf::LinkConstSharedPtr geometry_link;
  for (const auto& [name, link] : model->links_) {
    if (link->collision_array.empty() && link->visual_array.empty()) continue;
    if (geometry_link) {
      throw ConfigError(urdf.filename().string() + ": links '" + geometry_link->name + "' and '" + name +
                        "' both have geometry; only one-link objects are supported");
    }
    geometry_link = link;
  }
  if (!geometry_link) return out;  // a URDF for the mass only
  MeshLoadOptions visual_options = config.mesh;
  visual_options.max_triangles = config.max_visual_triangles;
  auto collisions = geometry_link->collision_array;
  if (collisions.empty() && geometry_link->collision) collisions.push_back(geometry_link->collision);
  auto visuals = geometry_link->visual_array;
  if (visuals.empty() && geometry_link->visual) visuals.push_back(geometry_link->visual);
  for (const auto& c : collisions) {
    out.collision.append_parts(urdf_geometry(c->geometry, c->origin, urdf, config.mesh));
    if (c->geometry && c->geometry->type == urdf::Geometry::MESH) {
      out.collision_files.push_back(static_cast<const urdf::Mesh&>(*c->geometry).filename);
    }
  }
  try {
    for (const auto& v : visuals) out.visual.append_parts(urdf_geometry(v->geometry, v->origin, urdf, visual_options));
  } catch (const ConfigError& e) {  // the camera can still see the collision mesh
    out.visual = {};
    out.visual_problem = std::string("visual mesh unusable (") + e.what() + "): the camera sees the collision mesh";
  }
  out.friction = urdf_lateral_friction(urdf, geometry_link->name);
  return out;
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
  if (max_visual_triangles == 0) problems.emplace_back("max_visual_triangles must be positive");
  if (!(mesh.unit > 0)) problems.emplace_back("mesh.unit must be positive");
  return problems;
}

ObjectCatalog::ObjectCatalog(const ObjectCatalogConfig& config) : config_(config) { throw_if_invalid(config_); }

ObjectCatalog ObjectCatalog::procedural(const ObjectCatalogConfig& config) { return ObjectCatalog(config); }

ObjectCatalog::Entry ObjectCatalog::load_entry(const std::string& path, std::string& note) const {
  const fs::path entry(path);
  std::vector<std::string> notes;
  fs::path urdf_file;
  std::vector<fs::path> mesh_files;
  if (fs::is_directory(entry)) {
    std::vector<fs::path> files;
    for (const auto& f : fs::directory_iterator(entry)) files.push_back(f.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      if (is_mesh_file(f)) mesh_files.push_back(f);
      if (lower(f.extension().string()) != ".urdf") continue;  // textures, .mtl, ...
      if (!urdf_file.empty()) throw ConfigError("holds more than one .urdf");
      urdf_file = f;
    }
  } else if (is_mesh_file(entry)) {
    mesh_files.push_back(entry);
  } else {
    throw ConfigError("neither a mesh file (.obj, .stl, .ply) nor a folder");
  }

  Entry e;
  e.name = fs::is_directory(entry) ? entry.filename().string() : entry.stem().string();
  UrdfObject from_urdf;
  if (!urdf_file.empty()) from_urdf = read_urdf(urdf_file, config_);
  std::string contact_source;
  if (!from_urdf.visual_problem.empty()) notes.push_back(from_urdf.visual_problem);
  if (!from_urdf.collision.triangles.empty()) {
    e.mesh = std::move(from_urdf.collision);
    contact_source = "collision mesh";
    for (const auto& f : from_urdf.collision_files) contact_source += " " + fs::path(f).filename().string();
  } else if (!from_urdf.visual.triangles.empty()) {
    e.mesh = from_urdf.visual;  // a URDF with only a <visual>: its geometry is all there is
    notes.push_back("the URDF has no <collision>: its <visual> geometry is used for contact");
  } else {
    if (mesh_files.empty()) throw ConfigError("holds no mesh file (.obj, .stl, .ply)");
    if (mesh_files.size() > 1) {
      throw ConfigError("holds " + std::to_string(mesh_files.size()) +
                        " mesh files and no .urdf whose <collision> and <visual> say which is which");
    }
    const fs::path& mesh_file = mesh_files.front();
    try {
      e.mesh = load_mesh(mesh_file.string(), config_.mesh);
    } catch (const std::runtime_error& error) {
      throw ConfigError(error.what());
    }
    contact_source = "mesh " + mesh_file.filename().string();
  }
  if (config_.require_closed) {
    auto contact = closed_for_contact(e.mesh);
    if (!contact) throw ConfigError(contact_source + ": " + contact.error());
    if (!contact->repair.empty()) notes.push_back(contact_source + ": " + contact->repair);
    e.mesh = std::move(contact->mesh);
  }
  // The object frame: the contact mesh's bounding-box centre; the visual mesh moves with it.
  const Eigen::Vector3f centre = e.mesh.bounds().center();
  e.mesh = e.mesh.centred();
  if (!from_urdf.visual.triangles.empty() && e.mesh.triangles.size() > 0) {
    e.visual = from_urdf.visual.transformed(Eigen::Isometry3f(Eigen::Translation3f(-centre)));
  }
  if (e.mesh.part_count() > 1) {
    notes.insert(notes.begin(), std::to_string(e.mesh.part_count()) + " convex parts");
  }
  e.mass = from_urdf.mass;
  e.friction = from_urdf.friction;
  for (const auto& n : notes) note += (note.empty() ? "" : "; ") + n;
  return e;
}

ObjectCatalog ObjectCatalog::from_directory(const std::string& dir, const ObjectCatalogConfig& config) {
  ObjectCatalog catalog(config);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw ConfigError("object catalog: " + dir + " is not a folder");
  std::vector<fs::path> entries;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().filename().string().front() != '.') entries.push_back(e.path());
  }
  std::sort(entries.begin(), entries.end());
  std::string refused;
  for (const auto& entry : entries) {
    ObjectSetEntry r;
    r.entry = entry.string();
    r.name = fs::is_directory(entry) ? entry.filename().string() : entry.stem().string();
    try {
      for (const auto& other : catalog.entries_) {
        if (other.name == r.name) throw ConfigError("a second object named '" + r.name + "'");
      }
      catalog.entries_.push_back(catalog.load_entry(entry.string(), r.note));
      r.usable = true;
    } catch (const ConfigError& error) {
      r.note = error.what();
      refused += " " + entry.filename().string() + ": " + r.note + ";";
    }
    catalog.report_.push_back(std::move(r));
  }
  if (catalog.entries_.empty()) {
    throw ConfigError("object catalog: " + dir + " holds no objects" + (refused.empty() ? "" : " that can be used:" + refused));
  }
  return catalog;
}

SceneObject ObjectCatalog::draw(std::mt19937_64& rng) const {
  Shape shape;
  double given_mass = 0;  // kg, from a URDF
  double given_friction = 0;
  TriangleMesh visual;
  if (entries_.empty()) {
    shape = procedural_shape(rng, config_.training_shapes);
  } else {
    const Entry& e = entries_[std::uniform_int_distribution<size_t>(0, entries_.size() - 1)(rng)];
    shape = {e.name, e.mesh};
    visual = e.visual;
    given_mass = e.mass;
    given_friction = e.friction;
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
  o.visual = scale == 1 ? std::move(visual) : visual.scaled(static_cast<float>(scale));
  o.mass = given_mass > 0 ? given_mass * scale * scale * scale
                          : std::clamp(config_.density * o.mesh.volume(), config_.mass_min, config_.mass_max);
  o.friction = range(config_.friction_min, config_.friction_max);  // drawn always: the same rng sequence
  if (given_friction > 0) o.friction = given_friction;
  return o;
}

std::vector<std::string> ObjectCatalog::names() const {
  std::vector<std::string> names;
  if (entries_.empty()) {
    names = {"box", "cylinder", "ellipsoid", "capsule", "superquadric", "sphere", "mug", "bowl", "l_shape", "t_shape"};
    for (int level = 0; level <= kMaxEvolvedComplexity; ++level) names.push_back("evolved_" + std::to_string(level));
    if (config_.training_shapes) {
      for (const char* name : {"flat_box", "small_box", "small_cylinder", "pot"}) names.emplace_back(name);
    }
  }
  for (const auto& e : entries_) names.push_back(e.name);
  return names;
}

}  // namespace graspd::sim
