#include "internal/physics_geometry.hpp"

#include <cstddef>
#include <vector>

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
  return model;
}

}  // namespace graspd::sim::internal
