// Object catalogs: the procedural set, a folder of meshes with URDF masses, and the scaling rules.
#include <map>
#include <set>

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

TEST(ObjectCatalog, BadFoldersNameTheOffendingEntry) {
  const auto dir = scratch_dir();
  EXPECT_NE(folder_error(dir).find("holds no objects"), std::string::npos);
  EXPECT_NE(folder_error(dir / "missing").find("is not a folder"), std::string::npos);

  write_text(dir / "cube.obj", obj_text(make_box({0.05f, 0.05f, 0.05f})));
  EXPECT_EQ(folder_error(dir), "");
  write_text(dir / "notes.txt", "a note");
  EXPECT_NE(folder_error(dir).find("notes.txt: neither a mesh file"), std::string::npos) << folder_error(dir);
  std::filesystem::remove(dir / "notes.txt");

  write_text(dir / "empty" / "readme.md", "no mesh");
  EXPECT_NE(folder_error(dir).find("empty: holds no mesh file"), std::string::npos) << folder_error(dir);
  write_text(dir / "empty" / "a.stl", "solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0\n");
  EXPECT_NE(folder_error(dir).find("empty: load_mesh"), std::string::npos) << folder_error(dir);
  std::filesystem::remove_all(dir / "empty");

  TriangleMesh open = make_box({0.05f, 0.05f, 0.05f});
  open.triangles.pop_back();
  write_text(dir / "open.obj", obj_text(open));
  EXPECT_NE(folder_error(dir).find("open.obj: the mesh is not closed"), std::string::npos) << folder_error(dir);
  ObjectCatalogConfig ray_casting;
  ray_casting.require_closed = false;
  EXPECT_EQ(folder_error(dir, ray_casting), "");
  std::filesystem::remove(dir / "open.obj");

  write_text(dir / "two" / "a.obj", obj_text(make_box({0.05f, 0.05f, 0.05f})));
  write_text(dir / "two" / "a.urdf",
             "<robot name='x'><link name='l'><inertial><mass value='-1'/>"
             "<inertia ixx='1' ixy='0' ixz='0' iyy='1' iyz='0' izz='1'/></inertial></link></robot>");
  EXPECT_NE(folder_error(dir).find("two: a.urdf: link 'l' has a mass that is not positive"), std::string::npos)
      << folder_error(dir);
  write_text(dir / "two" / "a.urdf", "<robot");
  EXPECT_NE(folder_error(dir).find("two: cannot parse a.urdf"), std::string::npos) << folder_error(dir);
  std::filesystem::remove(dir / "two" / "a.urdf");
  write_text(dir / "cube" / "cube.obj", obj_text(make_box({0.05f, 0.05f, 0.05f})));
  EXPECT_NE(folder_error(dir).find("cube.obj: a second object named 'cube'"), std::string::npos) << folder_error(dir);
  std::filesystem::remove_all(dir / "cube");
  write_text(dir / "two" / "b.ply", "ply\n");
  EXPECT_NE(folder_error(dir).find("two: holds more than one mesh file"), std::string::npos) << folder_error(dir);

  ObjectCatalogConfig bad;
  bad.width_min = 0.2;
  bad.friction_min = -1;
  EXPECT_THROW(ObjectCatalog::procedural(bad), ConfigError);
  EXPECT_EQ(bad.validate().size(), 2u);
}

}  // namespace
}  // namespace graspd::sim
