#include "graspd/sim/mesh.hpp"

#include <cmath>

namespace graspd::sim {
namespace {

/// Signed power used by superquadrics: sign(x) |x|^e.
float spow(float x, float e) { return std::copysign(std::pow(std::abs(x), e), x); }

/// A closed surface of revolution-like grid: rings x segments vertices plus two poles, given a
/// function (latitude in [-pi/2, pi/2], longitude in [-pi, pi)) -> point.
template <class Fn>
TriangleMesh lat_long_mesh(int rings, int segments, Fn point) {
  TriangleMesh m;
  m.vertices.push_back(point(-static_cast<float>(M_PI) / 2, 0.0f));  // south pole
  for (int r = 1; r < rings; ++r) {
    const float lat = -static_cast<float>(M_PI) / 2 + static_cast<float>(M_PI) * r / rings;
    for (int s = 0; s < segments; ++s) {
      const float lon = -static_cast<float>(M_PI) + 2 * static_cast<float>(M_PI) * s / segments;
      m.vertices.push_back(point(lat, lon));
    }
  }
  m.vertices.push_back(point(static_cast<float>(M_PI) / 2, 0.0f));  // north pole
  const int north = static_cast<int>(m.vertices.size()) - 1;
  const auto ring = [&](int r, int s) { return 1 + (r - 1) * segments + (s % segments); };
  for (int s = 0; s < segments; ++s) m.triangles.emplace_back(0, ring(1, s + 1), ring(1, s));
  for (int r = 1; r < rings - 1; ++r) {
    for (int s = 0; s < segments; ++s) {
      m.triangles.emplace_back(ring(r, s), ring(r, s + 1), ring(r + 1, s + 1));
      m.triangles.emplace_back(ring(r, s), ring(r + 1, s + 1), ring(r + 1, s));
    }
  }
  for (int s = 0; s < segments; ++s) m.triangles.emplace_back(north, ring(rings - 1, s), ring(rings - 1, s + 1));
  return m;
}

}  // namespace

Eigen::AlignedBox3f TriangleMesh::bounds() const {
  Eigen::AlignedBox3f b;
  for (const auto& v : vertices) b.extend(v);
  return b;
}

double TriangleMesh::volume() const {
  double v = 0;
  for (const auto& t : triangles) {
    v += vertices[t[0]].cast<double>().dot(vertices[t[1]].cast<double>().cross(vertices[t[2]].cast<double>()));
  }
  return v / 6.0;
}

TriangleMesh TriangleMesh::transformed(const Eigen::Isometry3f& T) const {
  TriangleMesh m = *this;
  for (auto& v : m.vertices) v = T * v;
  return m;
}

TriangleMesh make_box(const Eigen::Vector3f& size) {
  TriangleMesh m;
  const Eigen::Vector3f h = 0.5f * size;
  for (int i = 0; i < 8; ++i) {
    m.vertices.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
  }
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    m.triangles.emplace_back(f[0], f[1], f[2]);
    m.triangles.emplace_back(f[0], f[2], f[3]);
  }
  return m;
}

TriangleMesh make_cylinder(float radius, float height, int segments) {
  TriangleMesh m;
  const float h = 0.5f * height;
  m.vertices.emplace_back(0, 0, -h);
  m.vertices.emplace_back(0, 0, h);
  for (int s = 0; s < segments; ++s) {
    const float a = 2 * static_cast<float>(M_PI) * s / segments;
    m.vertices.emplace_back(radius * std::cos(a), radius * std::sin(a), -h);
    m.vertices.emplace_back(radius * std::cos(a), radius * std::sin(a), h);
  }
  for (int s = 0; s < segments; ++s) {
    const int b0 = 2 + 2 * s, t0 = b0 + 1, b1 = 2 + 2 * ((s + 1) % segments), t1 = b1 + 1;
    m.triangles.emplace_back(0, b1, b0);
    m.triangles.emplace_back(1, t0, t1);
    m.triangles.emplace_back(b0, b1, t1);
    m.triangles.emplace_back(b0, t1, t0);
  }
  return m;
}

TriangleMesh make_superquadric(const Eigen::Vector3f& a, float e1, float e2, int rings, int segments) {
  return lat_long_mesh(rings, segments, [&](float lat, float lon) {
    const float cl = std::cos(lat), sl = std::sin(lat);
    return Eigen::Vector3f(a.x() * spow(cl, e1) * spow(std::cos(lon), e2), a.y() * spow(cl, e1) * spow(std::sin(lon), e2),
                           a.z() * spow(sl, e1));
  });
}

TriangleMesh make_ellipsoid(const Eigen::Vector3f& semi_axes, int rings, int segments) {
  return make_superquadric(semi_axes, 1.0f, 1.0f, rings, segments);
}

TriangleMesh make_capsule(float radius, float height, int rings, int segments) {
  // Latitudes of the two hemispheres; the cylinder part joins them at the equator.
  return lat_long_mesh(2 * rings, segments, [&](float lat, float lon) {
    const float z = radius * std::sin(lat) + (lat >= 0 ? 0.5f * height : -0.5f * height);
    return Eigen::Vector3f(radius * std::cos(lat) * std::cos(lon), radius * std::cos(lat) * std::sin(lon), z);
  });
}

}  // namespace graspd::sim
