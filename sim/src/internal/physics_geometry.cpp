#include "internal/physics_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <map>
#include <tuple>
#include <vector>

#include <fcl/narrowphase/collision.h>

namespace graspd::sim::internal {

SimTK::Rotation to_simtk_rotation(const Eigen::Matrix3d& R) {
  SimTK::Mat33 m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = R(r, c);
  return SimTK::Rotation(m);
}

Eigen::Isometry3d from_simtk(const SimTK::Transform& X) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = X.R().asMat33()(r, c);
    T.translation()[r] = X.p()[r];
  }
  return T;
}

TriangleMesh refined(const TriangleMesh& mesh, double max_edge) {
  double longest = 0;
  for (const auto& t : mesh.triangles)
    for (int e = 0; e < 3; ++e) {
      longest = std::max(longest, static_cast<double>((mesh.vertices[t[e]] - mesh.vertices[t[(e + 1) % 3]]).norm()));
    }
  const int k = max_edge > 0 ? static_cast<int>(std::ceil(longest / max_edge - 1e-9)) : 1;
  if (k <= 1) return mesh;
  TriangleMesh out;
  out.vertices = mesh.vertices;
  // Points on an edge are keyed by (lower vertex, higher vertex, steps from the lower) and placed
  // from the lower vertex, so both triangles of an edge share them exactly.
  std::map<std::tuple<int, int, int>, int> on_edge;
  const auto edge_point = [&](int a, int b, int steps_from_a) {
    if (steps_from_a == 0) return a;
    if (steps_from_a == k) return b;
    if (a > b) {
      std::swap(a, b);
      steps_from_a = k - steps_from_a;
    }
    const auto [it, added] = on_edge.try_emplace({a, b, steps_from_a}, static_cast<int>(out.vertices.size()));
    if (added) {
      out.vertices.push_back(mesh.vertices[a] + (mesh.vertices[b] - mesh.vertices[a]) * (static_cast<float>(steps_from_a) / k));
    }
    return it->second;
  };
  std::vector<int> grid;
  for (const auto& t : mesh.triangles) {
    const int a = t[0], b = t[1], c = t[2];
    // Grid point (i, j) = a + i/k (b - a) + j/k (c - a), i + j <= k.
    grid.assign(static_cast<std::size_t>((k + 1) * (k + 1)), -1);
    const auto at = [&](int i, int j) -> int& { return grid[static_cast<std::size_t>(i * (k + 1) + j)]; };
    for (int i = 0; i <= k; ++i)
      for (int j = 0; i + j <= k; ++j) {
        if (j == 0) {
          at(i, j) = edge_point(a, b, i);
        } else if (i == 0) {
          at(i, j) = edge_point(a, c, j);
        } else if (i + j == k) {
          at(i, j) = edge_point(b, c, j);
        } else {
          at(i, j) = static_cast<int>(out.vertices.size());
          out.vertices.push_back(mesh.vertices[a] + (mesh.vertices[b] - mesh.vertices[a]) * (static_cast<float>(i) / k) +
                                 (mesh.vertices[c] - mesh.vertices[a]) * (static_cast<float>(j) / k));
        }
      }
    for (int i = 0; i < k; ++i)
      for (int j = 0; i + j < k; ++j) {
        out.triangles.emplace_back(at(i, j), at(i + 1, j), at(i, j + 1));
        if (i + j + 1 < k) out.triangles.emplace_back(at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
      }
  }
  return out;
}

ContactWorld::ContactWorld(double transition_velocity)
    : matter(system), forces(system), tracker(system), contact(system, tracker) {
  contact.setTransitionVelocity(transition_velocity);
  SimTK::Force::Gravity(forces, matter, -SimTK::ZAxis, 9.81);
}

void ContactWorld::add_floor(double height, const SimTK::ContactSurface& surface) {
  // HalfSpace occupies x > 0 of its frame (outward normal -x); +90 deg about y maps -x to +z.
  matter.Ground().updBody().addContactSurface(
      SimTK::Transform(SimTK::Rotation(SimTK::Pi / 2, SimTK::YAxis), SimTK::Vec3(0, 0, height)), surface);
}

SimTK::ContactGeometry::TriangleMesh contact_mesh(const TriangleMesh& mesh) {
  SimTK::PolygonalMesh pm;
  for (const auto& v : mesh.vertices) pm.addVertex(SimTK::Vec3(v.x(), v.y(), v.z()));
  SimTK::Array_<int> face(3);
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) face[k] = t[k];
    pm.addFace(face);
  }
  return SimTK::ContactGeometry::TriangleMesh(pm);
}

std::vector<SimTK::ContactGeometry::TriangleMesh> contact_meshes(const TriangleMesh& mesh, double max_edge) {
  std::vector<SimTK::ContactGeometry::TriangleMesh> out;
  if (mesh.part_count() == 1) {
    out.push_back(contact_mesh(max_edge > 0 ? refined(mesh, max_edge) : mesh));
    return out;
  }
  for (const TriangleMesh& part : mesh.parts()) out.push_back(contact_mesh(max_edge > 0 ? refined(part, max_edge) : part));
  return out;
}

bool collide(const fcl::CollisionGeometryd& a, const Eigen::Isometry3d& T_world_a, const fcl::CollisionGeometryd& b,
             const Eigen::Isometry3d& T_world_b) {
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  fcl::collide(&a, T_world_a, &b, T_world_b, request, result);
  return result.isCollision();
}

std::shared_ptr<FclMesh> fcl_mesh(const TriangleMesh& mesh) {
  std::vector<fcl::Vector3d> vertices;
  vertices.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices) vertices.push_back(v.cast<double>());
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    triangles.emplace_back(static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]), static_cast<std::size_t>(t[2]));
  }
  auto model = std::make_shared<FclMesh>();
  model->beginModel(static_cast<int>(triangles.size()), static_cast<int>(vertices.size()));
  model->addSubModel(vertices, triangles);
  model->endModel();
  model->computeLocalAABB();  // aabb_center/aabb_radius: the broad phase of internal::gripper_hits
  return model;
}

}  // namespace graspd::sim::internal
