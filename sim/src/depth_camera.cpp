#include "graspd/sim/depth_camera.hpp"

#include <limits>
#include <stdexcept>

#include <embree3/rtcore.h>

namespace graspd::sim {

struct RayCastScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<uint16_t> ids;  // by geometry id
  bool committed = false;

  Impl() {
    device = rtcNewDevice("threads=1");  // we parallelise over rows ourselves
    if (!device) throw std::runtime_error("Embree: cannot create a device");
    scene = rtcNewScene(device);
  }
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

RayCastScene::RayCastScene() : impl_(std::make_unique<Impl>()) {}
RayCastScene::~RayCastScene() = default;
RayCastScene::RayCastScene(RayCastScene&&) noexcept = default;
RayCastScene& RayCastScene::operator=(RayCastScene&&) noexcept = default;

void RayCastScene::add(const TriangleMesh& mesh, const Eigen::Isometry3f& T, uint16_t id) {
  RTCGeometry geometry = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                               3 * sizeof(float), mesh.vertices.size()));
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3f p = T * mesh.vertices[i];
    vertices[3 * i] = p.x();
    vertices[3 * i + 1] = p.y();
    vertices[3 * i + 2] = p.z();
  }
  auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                 3 * sizeof(unsigned), mesh.triangles.size()));
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k) indices[3 * i + k] = static_cast<unsigned>(mesh.triangles[i][k]);
  }
  rtcCommitGeometry(geometry);
  const unsigned geometry_id = rtcAttachGeometry(impl_->scene, geometry);
  rtcReleaseGeometry(geometry);
  if (impl_->ids.size() <= geometry_id) impl_->ids.resize(geometry_id + 1, 0);
  impl_->ids[geometry_id] = id;
  impl_->committed = false;
}

void RayCastScene::commit() {
  rtcCommitScene(impl_->scene);
  impl_->committed = true;
}

double RayCastScene::cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, uint16_t* id,
                          Eigen::Vector3d* normal) const {
  if (!impl_->committed) throw std::logic_error("RayCastScene::cast before commit()");
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh{};
  rh.ray.org_x = static_cast<float>(origin.x());
  rh.ray.org_y = static_cast<float>(origin.y());
  rh.ray.org_z = static_cast<float>(origin.z());
  rh.ray.dir_x = static_cast<float>(direction.x());
  rh.ray.dir_y = static_cast<float>(direction.y());
  rh.ray.dir_z = static_cast<float>(direction.z());
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = std::numeric_limits<float>::infinity();
  rh.ray.mask = 0xffffffffu;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return -1.0;
  if (id) *id = impl_->ids[rh.hit.geomID];
  if (normal) *normal = Eigen::Vector3d(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z).normalized();
  return rh.ray.tfar;
}

DepthImage RayCastScene::render(const PinholeCamera& camera, const Eigen::Isometry3d& T_world_camera, double max_range) const {
  if (!impl_->committed) throw std::logic_error("RayCastScene::render before commit()");
  DepthImage out;
  out.depth.create(camera.height, camera.width);
  out.mask.create(camera.height, camera.width);
  const Eigen::Vector3d origin = T_world_camera.translation();
  const Eigen::Matrix3d R = T_world_camera.linear();
  const float nan = std::numeric_limits<float>::quiet_NaN();
#pragma omp parallel for schedule(dynamic, 8)
  for (int v = 0; v < camera.height; ++v) {
    float* depth = out.depth.ptr<float>(v);
    uint16_t* mask = out.mask.ptr<uint16_t>(v);
    for (int u = 0; u < camera.width; ++u) {
      // A direction with unit z in the camera frame: the hit distance along it is the depth.
      const Eigen::Vector3d d = R * Eigen::Vector3d((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy, 1.0);
      uint16_t id = 0;
      const double t = cast(origin, d, &id);
      const bool hit = t > 0 && t <= max_range;
      depth[u] = hit ? static_cast<float>(t) : nan;
      mask[u] = hit ? id : 0;
    }
  }
  return out;
}

}  // namespace graspd::sim
