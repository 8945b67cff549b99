// Object catalogs: the procedural set, a folder of meshes with URDF masses, and the scaling rules.
#include <map>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "graspd/sim/objects.hpp"
#include "mesh_files.hpp"

namespace graspd::sim {
namespace {

using testing::obj_text;
using testing::scratch_dir;
using testing::write_text;

constexpr const char* kMugUrdf = R"(<?xml version="1.0"?>
<robot name="mug">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/>
    </inertial>
  </link>
</robot>
)";

/// block.obj, cube.obj and mug/ (mug.obj, mug.urdf with 0.35 kg, a texture to ignore).
std::filesystem::path object_folder() {
  const auto dir = scratch_dir();
  write_text(dir / "cube.obj", obj_text(make_box({0.05f, 0.05f, 0.05f})));
  write_text(dir / "block.obj", obj_text(make_box({0.12f, 0.03f, 0.05f}), {1, 2, 3}));
  write_text(dir / "mug" / "mug.obj", obj_text(make_mug(0.04f, 0.1f, 0.005f, 0.008f, 0.025f)));
  write_text(dir / "mug" / "mug.urdf", kMugUrdf);
  write_text(dir / "mug" / "texture.png", "not an image");
  write_text(dir / ".hidden", "skipped");
  return dir;
}

/// The object's smaller horizontal extent: what the scaling rules set.
float width(const SceneObject& o) { return o.mesh.bounds().sizes().head<2>().minCoeff(); }

std::map<std::string, std::vector<SceneObject>> draw_many(const ObjectCatalog& catalog, int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::map<std::string, std::vector<SceneObject>> by_name;
  for (int i = 0; i < n; ++i) {
    SceneObject o = catalog.draw(rng);
    by_name[o.shape].push_back(std::move(o));
  }
  return by_name;
}

TEST(ObjectCatalog, FolderGivesOneObjectPerEntryWithTheUrdfMass) {
  const ObjectCatalogConfig config;
  const ObjectCatalog catalog = ObjectCatalog::from_directory(object_folder().string(), config);
  EXPECT_EQ(catalog.names(), (std::vector<std::string>{"block", "cube", "mug"}));
  const auto drawn = draw_many(catalog, 60, 1);
  ASSERT_EQ(drawn.size(), 3u);
  for (const auto& [name, objects] : drawn) {
    for (const auto& o : objects) {
      EXPECT_GE(o.friction, config.friction_min);
      EXPECT_LE(o.friction, config.friction_max);
      EXPECT_LT(o.mesh.bounds().center().norm(), 1e-6f) << name;
      const double expected = name == "mug" ? 0.35 : config.density * o.mesh.volume();
      EXPECT_NEAR(o.mass, expected, 1e-9) << name;
    }
  }
  // none: the file's sizes.
  EXPECT_TRUE(drawn.at("block").front().mesh.bounds().sizes().isApprox(Eigen::Vector3f(0.12f, 0.03f, 0.05f), 1e-5f));
  EXPECT_NEAR(drawn.at("cube").front().mass, 400 * 0.05 * 0.05 * 0.05, 1e-7);
}

TEST(ObjectCatalog, ScalingRulesGiveTheWidthsTheyPromise) {
  const std::string dir = object_folder().string();
  ObjectCatalogConfig config;
  config.scaling = ObjectScaling::gripper_fit;
  for (const auto& [name, objects] : draw_many(ObjectCatalog::from_directory(dir, config), 30, 2)) {
    for (const auto& o : objects) EXPECT_NEAR(width(o), 0.8 * 0.08, 1e-6) << name;
  }
  const auto mug = draw_many(ObjectCatalog::from_directory(dir, config), 30, 2).at("mug").front();
  const double s = 0.064 / width(draw_many(ObjectCatalog::from_directory(dir), 30, 2).at("mug").front());
  EXPECT_NEAR(mug.mass, 0.35 * s * s * s, 1e-6) << "a URDF mass scales with the volume";

  config.scaling = ObjectScaling::width_range;
  std::set<float> widths;
  for (const auto& [name, objects] : draw_many(ObjectCatalog::from_directory(dir, config), 30, 3)) {
    for (const auto& o : objects) {
      EXPECT_GE(width(o), 0.06f - 1e-6f) << name;
      EXPECT_LE(width(o), 0.10f + 1e-6f) << name;
      widths.insert(width(o));
    }
  }
  EXPECT_GT(widths.size(), 20u) << "widths are drawn, not fixed";

  config.scaling = ObjectScaling::none;
  config.jitter = true;
  const auto jittered = draw_many(ObjectCatalog::from_directory(dir, config), 30, 4);
  for (const auto& o : jittered.at("block")) {
    const float s_block = o.mesh.bounds().sizes().x() / 0.12f;
    EXPECT_GE(s_block, 0.8f - 1e-5f);
    EXPECT_LE(s_block, 1.2f + 1e-5f);
    EXPECT_TRUE(o.mesh.bounds().sizes().isApprox(s_block * Eigen::Vector3f(0.12f, 0.03f, 0.05f), 1e-5f)) << "uniform";
  }
  config.scaling = ObjectScaling::gripper_fit;
  for (const auto& [name, objects] : draw_many(ObjectCatalog::from_directory(dir, config), 30, 5)) {
    for (const auto& o : objects) {
      EXPECT_GE(width(o), 0.8 * 0.064 - 1e-6) << name;
      EXPECT_LE(width(o), 1.2 * 0.064 + 1e-6) << name;
    }
  }
}

TEST(ObjectCatalog, DrawsRepeatPerRngState) {
  ObjectCatalogConfig config;
  config.scaling = ObjectScaling::width_range;
  config.jitter = true;
  for (const ObjectCatalog& catalog :
       {ObjectCatalog::from_directory(object_folder().string(), config), ObjectCatalog::procedural(config)}) {
    std::mt19937_64 a(9), b(9);
    for (int i = 0; i < 20; ++i) {
      const SceneObject x = catalog.draw(a), y = catalog.draw(b);
      EXPECT_EQ(x.shape, y.shape);
      EXPECT_EQ(x.mass, y.mass);
      EXPECT_EQ(x.friction, y.friction);
      ASSERT_EQ(x.mesh.vertices.size(), y.mesh.vertices.size());
      EXPECT_EQ(x.mesh.vertices.front(), y.mesh.vertices.front());
    }
  }
}

TEST(ObjectCatalog, ProceduralDrawsEveryKindClosedWithinBudgetAndGraspable) {
  const ObjectCatalogConfig config;
  const ObjectCatalog catalog = ObjectCatalog::procedural(config);
  const auto drawn = draw_many(catalog, 600, 6);
  std::set<std::string> kinds;
  const auto names = catalog.names();
  for (const auto& [name, objects] : drawn) {
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
    kinds.insert(name.rfind("evolved_", 0) == 0 ? "evolved" : name);
    for (const auto& o : objects) {
      EXPECT_TRUE(o.mesh.is_closed()) << name;
      EXPECT_LE(o.mesh.triangles.size(), 400u) << name;
      EXPECT_LE(o.mesh.bounds().sizes().minCoeff(), config.gripper_opening) << name << " fits nowhere";
      EXPECT_GE(o.mass, config.mass_min);
      EXPECT_LE(o.mass, config.mass_max);
    }
  }
  EXPECT_EQ(kinds.size(), 11u);
  EXPECT_EQ(drawn.size(), names.size()) << "every evolved level too";
}

TEST(ObjectCatalog, ScenesDrawFromTheCatalogTheyAreGiven) {
  const ObjectCatalog catalog = ObjectCatalog::from_directory(object_folder().string());
  const auto names = catalog.names();
  const auto from_catalog = [&](const SceneObject& o) {
    return std::find(names.begin(), names.end(), o.shape) != names.end();
  };
  PlacementOptions options;  // upright and unsettled: the objects' bases lie exactly on the table
  options.catalog = &catalog;
  options.settle = false;
  options.rotated_fraction = 0;
  const TabletopScene table = make_tabletop_scene(4, 3, options);
  ASSERT_EQ(table.objects.size(), 4u);
  for (const auto& o : table.objects) {
    EXPECT_TRUE(from_catalog(o)) << o.shape;
    EXPECT_NEAR(o.mesh.transformed(o.T_world_object).bounds().min().z(), table.table_height, 1e-4);
  }
  const DomesticScene domestic = make_domestic_scene(3, options);
  ASSERT_FALSE(domestic.objects.empty());
  for (const auto& o : domestic.objects) EXPECT_TRUE(from_catalog(o)) << o.shape;
  const TabletopScene again = make_tabletop_scene(4, 3, options);
  for (size_t i = 0; i < table.objects.size(); ++i) {
    EXPECT_EQ(table.objects[i].shape, again.objects[i].shape);
    EXPECT_TRUE(table.objects[i].T_world_object.isApprox(again.objects[i].T_world_object));
  }
}

/// The error of building a catalog from `dir`, or "" when it builds.
std::string folder_error(const std::filesystem::path& dir, const ObjectCatalogConfig& config = {}) {
  try {
    ObjectCatalog::from_directory(dir.string(), config);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

/// The report of `catalog` for the entry whose file or folder is called `filename`.
ObjectSetEntry report_of(const ObjectCatalog& catalog, const std::string& filename) {
  for (const auto& e : catalog.report()) {
    if (std::filesystem::path(e.entry).filename() == filename) return e;
  }
  ADD_FAILURE() << filename << " is not in the report";
  return {};
}

TEST(ObjectCatalog, UnusableEntriesAreReportedAndLeftOut) {
  const auto dir = scratch_dir();
  EXPECT_NE(folder_error(dir).find("holds no objects"), std::string::npos);
  EXPECT_NE(folder_error(dir / "missing").find("is not a folder"), std::string::npos);

  write_text(dir / "notes.txt", "a note");
  EXPECT_NE(folder_error(dir).find("holds no objects that can be used: notes.txt: neither a mesh file"),
            std::string::npos)
      << folder_error(dir);
  write_text(dir / "cube.obj", obj_text(make_box({0.05f, 0.05f, 0.05f})));
  write_text(dir / "empty" / "readme.md", "no mesh");
  write_text(dir / "broken" / "a.stl", "solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0\n");
  write_text(dir / "mass" / "a.obj", obj_text(make_box({0.05f, 0.05f, 0.05f})));
  write_text(dir / "mass" / "a.urdf",
             "<robot name='x'><link name='l'><inertial><mass value='-1'/>"
             "<inertia ixx='1' ixy='0' ixz='0' iyy='1' iyz='0' izz='1'/></inertial></link></robot>");
  write_text(dir / "unparsed" / "a.obj", obj_text(make_box({0.05f, 0.05f, 0.05f})));
  write_text(dir / "unparsed" / "a.urdf", "<robot");
  write_text(dir / "cube" / "cube.obj", obj_text(make_box({0.05f, 0.05f, 0.05f})));
  write_text(dir / "two" / "a.obj", obj_text(make_box({0.05f, 0.05f, 0.05f})));
  write_text(dir / "two" / "b.obj", obj_text(make_box({0.05f, 0.05f, 0.05f})));
  TriangleMesh open = make_box({0.05f, 0.05f, 0.05f});
  open.triangles.pop_back();
  write_text(dir / "open.obj", obj_text(open));

  const ObjectCatalog catalog = ObjectCatalog::from_directory(dir.string());
  EXPECT_EQ(catalog.names(), (std::vector<std::string>{"cube", "open"}));
  const auto refused = [&](const std::string& entry, const std::string& reason) {
    const ObjectSetEntry e = report_of(catalog, entry);
    EXPECT_FALSE(e.usable) << entry;
    EXPECT_NE(e.note.find(reason), std::string::npos) << entry << ": " << e.note;
  };
  refused("notes.txt", "neither a mesh file");
  refused("empty", "holds no mesh file");
  refused("broken", "load_mesh");
  refused("mass", "a.urdf: link 'l' has a mass that is not positive");
  refused("unparsed", "cannot parse a.urdf");
  refused("cube.obj", "a second object named 'cube'");
  refused("two", "holds 2 mesh files and no .urdf");
  EXPECT_TRUE(report_of(catalog, "cube").usable);
  EXPECT_EQ(report_of(catalog, "cube").note, "");
  const ObjectSetEntry hull = report_of(catalog, "open.obj");
  EXPECT_TRUE(hull.usable);
  EXPECT_EQ(hull.note, "mesh open.obj: not closed (3 open edges): its convex hull is used for contact");
  ObjectCatalogConfig ray_casting;
  ray_casting.require_closed = false;
  EXPECT_EQ(report_of(ObjectCatalog::from_directory(dir.string(), ray_casting), "open.obj").note, "");

  ObjectCatalogConfig bad;
  bad.width_min = 0.2;
  bad.friction_min = -1;
  EXPECT_THROW(ObjectCatalog::procedural(bad), ConfigError);
  EXPECT_EQ(bad.validate().size(), 2u);
}

/// pybullet's and YCB's layout: a URDF naming a textured visual mesh and a convex decomposition.
std::string model_urdf(const std::string& collision, const std::string& collision_origin, const std::string& scale,
                       double mass, double friction) {
  return R"(<?xml version="1.0"?>
<robot name="object">
  <link name="baseLink">
    <contact>
      <lateral_friction value=")" +
         std::to_string(friction) + R"("/>
      <rolling_friction value="0.0"/>
    </contact>
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value=")" +
         std::to_string(mass) + R"("/>
      <inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="textured_simple_reoriented.obj" scale=")" +
         scale + R"("/>
      </geometry>
      <material name="white"><color rgba="1 1 1 1"/></material>
    </visual>
    <collision>
      <origin )" +
         collision_origin + R"(/>
      <geometry>
        <mesh filename=")" +
         collision + R"(" scale=")" + scale + R"("/>
      </geometry>
    </collision>
  </link>
</robot>
)";
}

/// A visual OBJ as published: material library, texture coordinates, normals, triangles.
std::string textured_obj(const TriangleMesh& m) {
  std::ostringstream s;
  s.precision(9);
  s << "mtllib textured.mtl\nusemtl material_0\n";
  for (const auto& v : m.vertices) s << "v " << v.x() << ' ' << v.y() << ' ' << v.z() << "\nvt 0.5 0.5\nvn 0 0 1\n";
  for (const auto& t : m.triangles) {
    s << "f";
    for (int k = 0; k < 3; ++k) s << ' ' << t[k] + 1 << '/' << t[k] + 1 << '/' << t[k] + 1;
    s << '\n';
  }
  return s.str();
}

/// A public-format object set: blocks/ (a convex decomposition of three touching parts in quads
/// with corners on straight edges, one under 1 mm^2 per face, the collision mesh shifted in its
/// file and put back by the URDF origin), tiny/ (one part of 0.4 mm^2 faces, scaled and turned by
/// the URDF), leaky/ (a collision mesh with a hole) and flat/ (a flat one).
std::filesystem::path public_object_set() {
  using testing::BoxFaces;
  using testing::ObjWriter;
  using testing::box_faces;
  const auto dir = scratch_dir();
  const auto visual_files = [&](const std::filesystem::path& folder, const TriangleMesh& visual) {
    write_text(folder / "textured_simple_reoriented.obj", textured_obj(visual));
    write_text(folder / "textured.mtl", "newmtl material_0\nmap_Kd texture_map.png\n");
    write_text(folder / "texture_map.png", "not an image");
  };
  ObjWriter blocks;
  blocks.object("convex_0");
  box_faces(blocks, {0, 0, -0.01f}, {0.04f, 0.04f, 0.01f}, BoxFaces::collinear_quads);
  blocks.object("convex_1");
  box_faces(blocks, {0, 0, 0.01f}, {0.04f, 0.04f, 0.04f}, BoxFaces::collinear_quads);
  blocks.object("convex_2");
  box_faces(blocks, {0.04f, 0.015f, 0.02f}, {0.0408f, 0.0158f, 0.0208f}, BoxFaces::quads);
  write_text(dir / "blocks" / "collision_vhacd.obj", blocks.text());
  write_text(dir / "blocks" / "model.urdf", model_urdf("collision_vhacd.obj", R"(xyz="0 0 0.01" rpy="0 0 0")", "1 1 1", 0.3, 0.8));
  visual_files(dir / "blocks", make_box({0.0408f, 0.04f, 0.05f}).transformed(
                                   Eigen::Isometry3f(Eigen::Translation3f(0.0204f, 0.02f, 0.025f))));

  ObjWriter tiny;
  tiny.object("convex_0");
  box_faces(tiny, {0, 0, 0}, {0.01f, 0.005f, 0.005f}, BoxFaces::grid, 8);
  write_text(dir / "tiny" / "collision_vhacd.obj", tiny.text());
  write_text(dir / "tiny" / "model.urdf", model_urdf("collision_vhacd.obj", R"(xyz="0 0 0" rpy="0 0 1.5707963")", "2 2 2", 0.05, 0.5));
  visual_files(dir / "tiny", make_ellipsoid({0.01f, 0.005f, 0.005f}, 8, 12));

  TriangleMesh leaky = make_box({0.03f, 0.05f, 0.06f});
  leaky.triangles.pop_back();
  write_text(dir / "leaky" / "collision_vhacd.obj", obj_text(leaky));
  write_text(dir / "leaky" / "model.urdf", model_urdf("package://leaky/collision_vhacd.obj", R"(xyz="0 0 0")", "1 1 1", 0.2, 1.0));
  visual_files(dir / "leaky", make_box({0.03f, 0.05f, 0.06f}));

  write_text(dir / "flat" / "collision_vhacd.obj", "v 0 0 0\nv 0.05 0 0\nv 0.05 0.05 0\nv 0 0.05 0\nf 1//1 2//1 3//1 4//1\nvn 0 0 1\n");
  write_text(dir / "flat" / "model.urdf", model_urdf("collision_vhacd.obj", R"(xyz="0 0 0")", "1 1 1", 0.1, 0.5));
  visual_files(dir / "flat", make_box({0.05f, 0.05f, 0.001f}));
  return dir;
}

TEST(ObjectCatalog, PublicObjectSetsUseTheUrdfsCollisionAndVisualMeshes) {
  const ObjectCatalog catalog = ObjectCatalog::from_directory(public_object_set().string());
  EXPECT_EQ(catalog.names(), (std::vector<std::string>{"blocks", "leaky", "tiny"}));
  EXPECT_EQ(report_of(catalog, "blocks").note, "3 convex parts");
  EXPECT_EQ(report_of(catalog, "tiny").note, "");
  EXPECT_EQ(report_of(catalog, "leaky").note,
            "collision mesh collision_vhacd.obj: not closed (3 open edges): its convex hull is used for contact");
  EXPECT_FALSE(report_of(catalog, "flat").usable);
  EXPECT_NE(report_of(catalog, "flat").note.find("flat"), std::string::npos) << report_of(catalog, "flat").note;

  const auto drawn = draw_many(catalog, 30, 7);
  const SceneObject& blocks = drawn.at("blocks").front();
  ASSERT_EQ(blocks.mesh.part_count(), 3u);
  EXPECT_TRUE(blocks.mesh.is_closed());
  EXPECT_NEAR(blocks.mesh.volume(), 0.04 * 0.04 * 0.05 + 0.0008 * 0.0008 * 0.0008, 1e-8);
  EXPECT_DOUBLE_EQ(blocks.mass, 0.3);
  EXPECT_DOUBLE_EQ(blocks.friction, 0.8);
  // The collision origin puts the shifted decomposition back onto the visual mesh.
  ASSERT_EQ(blocks.visual.triangles.size(), 12u);
  EXPECT_TRUE(blocks.visual.bounds().min().isApprox(blocks.mesh.bounds().min(), 1e-4f));
  EXPECT_TRUE(blocks.visual.bounds().max().isApprox(blocks.mesh.bounds().max(), 1e-4f));

  const SceneObject& tiny = drawn.at("tiny").front();
  EXPECT_EQ(tiny.mesh.part_count(), 1u);
  EXPECT_EQ(tiny.mesh.triangles.size(), 6u * 8 * 8 * 2) << "no small triangle dropped";
  EXPECT_TRUE(tiny.mesh.is_closed());
  EXPECT_TRUE(tiny.mesh.bounds().sizes().isApprox(Eigen::Vector3f(0.01f, 0.02f, 0.01f), 1e-4f))
      << "scaled by 2 and turned 90 degrees about z: " << tiny.mesh.bounds().sizes().transpose();
  EXPECT_TRUE(tiny.visual.bounds().sizes().isApprox(Eigen::Vector3f(0.04f, 0.02f, 0.02f), 1e-3f))
      << "the visual mesh is scaled, not turned: " << tiny.visual.bounds().sizes().transpose();

  const SceneObject& leaky = drawn.at("leaky").front();
  EXPECT_TRUE(leaky.mesh.is_closed());
  EXPECT_NEAR(leaky.mesh.volume(), 0.03 * 0.05 * 0.06, 1e-9);

  // Scenes render the visual meshes and settle the decompositions as several convex pieces.
  PlacementOptions options;
  options.catalog = &catalog;
  const TabletopScene table = make_tabletop_scene(3, 4, options);
  EXPECT_FALSE(table.objects.empty());
  for (const auto& o : table.objects) EXPECT_FALSE(o.visual.triangles.empty()) << o.shape;
}

}  // namespace
}  // namespace graspd::sim
