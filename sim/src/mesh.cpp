#include "graspd/sim/mesh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <stdexcept>
#include <utility>

namespace graspd::sim {
namespace {

constexpr float kPi = static_cast<float>(M_PI);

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

/// A profile polyline (r, z) revolved about z, `segments` around, segment s spanning the angles
/// [phase + 2 pi s / segments, phase + 2 pi (s + 1) / segments]. The solid lies to the left of the
/// profile's direction (counter-clockwise around it in the (r, z) half-plane); profile ends with
/// r = 0 become one vertex on the axis.
class Lathe {
 public:
  Lathe(const std::vector<Eigen::Vector2f>& profile, int segments, float phase)
      : segments_(segments), pole_first_(profile.front().x() == 0.0f), pole_last_(profile.back().x() == 0.0f) {
    first_.resize(profile.size());
    for (size_t i = 0; i < profile.size(); ++i) {
      first_[i] = static_cast<int>(mesh_.vertices.size());
      const bool pole = (i == 0 && pole_first_) || (i + 1 == profile.size() && pole_last_);
      for (int s = 0; s < (pole ? 1 : segments); ++s) {
        const float a = phase + 2 * kPi * static_cast<float>(s) / static_cast<float>(segments);
        mesh_.vertices.emplace_back(profile[i].x() * std::cos(a), profile[i].x() * std::sin(a), profile[i].y());
      }
    }
  }

  /// The vertex of profile point i at the start of segment s (any s for a pole).
  int vertex(size_t i, int s) const {
    const bool pole = (i == 0 && pole_first_) || (i + 1 == first_.size() && pole_last_);
    return pole ? first_[i] : first_[i] + s % segments_;
  }

  /// Faces the surface between profile points i and i + 1 in every segment but those `skip` names.
  template <class Skip>
  TriangleMesh surface(Skip skip) && {
    for (size_t i = 0; i + 1 < first_.size(); ++i) {
      for (int s = 0; s < segments_; ++s) {
        if (skip(i, s)) continue;
        const int a = vertex(i, s), b = vertex(i, s + 1), c = vertex(i + 1, s + 1), d = vertex(i + 1, s);
        if (a != b) mesh_.triangles.emplace_back(a, b, c);
        if (c != d) mesh_.triangles.emplace_back(a, c, d);
      }
    }
    return std::move(mesh_);
  }
  TriangleMesh surface() && {
    return std::move(*this).surface([](size_t, int) { return false; });
  }

  TriangleMesh& mesh() { return mesh_; }

 private:
  TriangleMesh mesh_;
  int segments_;
  bool pole_first_, pole_last_;
  std::vector<int> first_;  ///< per profile point, its first vertex
};

/// A band of quads from loop `from` to loop `to` (corresponding vertices), oriented so that each
/// quad runs from[j] -> from[j+1] -> to[j+1] -> to[j]: a loop that bounds a removed face is passed
/// as `from` in that face's order, and as `to` in the reverse.
void join_loops(TriangleMesh& m, const std::vector<int>& from, const std::vector<int>& to) {
  const size_t n = from.size();
  for (size_t j = 0; j < n; ++j) {
    const size_t k = (j + 1) % n;
    m.triangles.emplace_back(from[j], from[k], to[k]);
    m.triangles.emplace_back(from[j], to[k], to[j]);
  }
}

/// The breakpoints with steps longer than max_step split evenly.
std::vector<float> refined(std::vector<float> breaks, float max_step) {
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
  std::vector<float> out = {breaks.front()};
  for (size_t i = 1; i < breaks.size(); ++i) {
    const float step = breaks[i] - breaks[i - 1];
    const int n = std::max(1, static_cast<int>(std::ceil(step / max_step - 1e-3f)));
    for (int k = 1; k <= n; ++k) out.push_back(breaks[i - 1] + step * static_cast<float>(k) / static_cast<float>(n));
  }
  return out;
}

/// The union of axis-aligned rectangles in xy extruded to `thickness` along z, centred, on a grid
/// with cells no longer than max_edge: large faces would leave the elastic-foundation contact,
/// which samples each face at its centroid, without samples under a finger.
TriangleMesh extrude_rectangles(const std::vector<Eigen::AlignedBox2f>& parts, float thickness, float max_edge) {
  std::vector<float> x_breaks, y_breaks;
  for (const auto& p : parts) {
    x_breaks.insert(x_breaks.end(), {p.min().x(), p.max().x()});
    y_breaks.insert(y_breaks.end(), {p.min().y(), p.max().y()});
  }
  const std::vector<float> xs = refined(x_breaks, max_edge), ys = refined(y_breaks, max_edge);
  const std::vector<float> zs = refined({-0.5f * thickness, 0.5f * thickness}, max_edge);
  const int nx = static_cast<int>(xs.size()) - 1, ny = static_cast<int>(ys.size()) - 1;
  const int nz = static_cast<int>(zs.size()) - 1;
  const auto inside = [&](int i, int j) {
    if (i < 0 || j < 0 || i >= nx || j >= ny) return false;
    const Eigen::Vector2f centre(0.5f * (xs[i] + xs[i + 1]), 0.5f * (ys[j] + ys[j + 1]));
    return std::any_of(parts.begin(), parts.end(), [&](const auto& p) { return p.contains(centre); });
  };
  TriangleMesh m;
  std::map<std::array<int, 3>, int> index_of;  // grid corner (i, j, k) -> vertex
  const auto corner = [&](int i, int j, int k) {
    const auto [it, added] = index_of.try_emplace({i, j, k}, static_cast<int>(m.vertices.size()));
    if (added) m.vertices.emplace_back(xs[i], ys[j], zs[k]);
    return it->second;
  };
  // A grid quad, turned so that its normal points along `outward`.
  const auto quad = [&](std::array<int, 4> q, const Eigen::Vector3f& outward) {
    const Eigen::Vector3f n = (m.vertices[q[1]] - m.vertices[q[0]]).cross(m.vertices[q[2]] - m.vertices[q[0]]);
    if (n.dot(outward) < 0) std::swap(q[1], q[3]);
    m.triangles.emplace_back(q[0], q[1], q[2]);
    m.triangles.emplace_back(q[0], q[2], q[3]);
  };
  // A cell's sides: the neighbour across it, its two corners (offsets from the cell's), outward.
  struct Side {
    int di, dj, ai, aj, bi, bj;
    Eigen::Vector3f outward;
  };
  const std::array<Side, 4> sides = {{{-1, 0, 0, 0, 0, 1, -Eigen::Vector3f::UnitX()},
                                      {1, 0, 1, 0, 1, 1, Eigen::Vector3f::UnitX()},
                                      {0, -1, 0, 0, 1, 0, -Eigen::Vector3f::UnitY()},
                                      {0, 1, 0, 1, 1, 1, Eigen::Vector3f::UnitY()}}};
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      if (!inside(i, j)) continue;
      using Cap = std::pair<int, Eigen::Vector3f>;  // layer, outward
      for (const auto& [k, outward] : {Cap{nz, Eigen::Vector3f::UnitZ()}, Cap{0, -Eigen::Vector3f::UnitZ()}}) {
        quad({corner(i, j, k), corner(i + 1, j, k), corner(i + 1, j + 1, k), corner(i, j + 1, k)}, outward);
      }
      for (const Side& side : sides) {
        if (inside(i + side.di, j + side.dj)) continue;
        for (int k = 0; k < nz; ++k) {
          const int a0 = corner(i + side.ai, j + side.aj, k), b0 = corner(i + side.bi, j + side.bj, k);
          const int a1 = corner(i + side.ai, j + side.aj, k + 1), b1 = corner(i + side.bi, j + side.bj, k + 1);
          quad({a0, b0, b1, a1}, side.outward);
        }
      }
    }
  }
  return m.centred();
}

/// A unit sphere: an icosahedron with every face split into 4^subdivisions, vertices on the sphere.
TriangleMesh make_icosphere(int subdivisions) {
  TriangleMesh m;
  const float g = (1.0f + std::sqrt(5.0f)) / 2;  // golden ratio
  for (const auto& v :
       {Eigen::Vector3f(-1, g, 0), Eigen::Vector3f(1, g, 0), Eigen::Vector3f(-1, -g, 0), Eigen::Vector3f(1, -g, 0),
        Eigen::Vector3f(0, -1, g), Eigen::Vector3f(0, 1, g), Eigen::Vector3f(0, -1, -g), Eigen::Vector3f(0, 1, -g),
        Eigen::Vector3f(g, 0, -1), Eigen::Vector3f(g, 0, 1), Eigen::Vector3f(-g, 0, -1), Eigen::Vector3f(-g, 0, 1)}) {
    m.vertices.push_back(v.normalized());
  }
  m.triangles = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int level = 0; level < subdivisions; ++level) {
    std::map<std::pair<int, int>, int> midpoint;
    const auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto [it, added] = midpoint.emplace(key, static_cast<int>(m.vertices.size()));
      if (added) m.vertices.push_back((m.vertices[a] + m.vertices[b]).normalized());
      return it->second;
    };
    std::vector<Eigen::Vector3i> finer;
    for (const auto& t : m.triangles) {
      const int ab = mid(t[0], t[1]), bc = mid(t[1], t[2]), ca = mid(t[2], t[0]);
      finer.insert(finer.end(), {{t[0], ab, ca}, {ab, t[1], bc}, {ca, bc, t[2]}, {ab, bc, ca}});
    }
    m.triangles = std::move(finer);
  }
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

TriangleMesh TriangleMesh::scaled(float s) const {
  TriangleMesh m = *this;
  for (auto& v : m.vertices) v *= s;
  return m;
}

TriangleMesh TriangleMesh::centred() const {
  const Eigen::Vector3f c = bounds().center();
  TriangleMesh m = *this;
  for (auto& v : m.vertices) v -= c;
  return m;
}

std::size_t TriangleMesh::open_edge_count() const {
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : triangles) {
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  }
  std::size_t open = 0;
  for (const auto& [edge, count] : directed) {
    if (count > 1 || directed.count({edge.second, edge.first}) == 0) ++open;
  }
  return open;
}

bool TriangleMesh::is_closed() const { return !triangles.empty() && open_edge_count() == 0; }

std::size_t TriangleMesh::part_count() const { return triangles.empty() ? 0 : part_starts.size() + 1; }

TriangleMesh TriangleMesh::part(std::size_t k) const {
  const std::size_t begin = k == 0 ? 0 : part_starts.at(k - 1);
  const std::size_t end = k < part_starts.size() ? part_starts[k] : triangles.size();
  TriangleMesh out;
  std::map<int, int> index;
  for (std::size_t i = begin; i < end; ++i) {
    Eigen::Vector3i t;
    for (int c = 0; c < 3; ++c) {
      const auto [it, added] = index.try_emplace(triangles[i][c], static_cast<int>(out.vertices.size()));
      if (added) out.vertices.push_back(vertices[static_cast<std::size_t>(triangles[i][c])]);
      t[c] = it->second;
    }
    out.triangles.push_back(t);
  }
  return out;
}

std::vector<TriangleMesh> TriangleMesh::parts() const {
  std::vector<TriangleMesh> out;
  for (std::size_t k = 0; k < part_count(); ++k) out.push_back(part(k));
  return out;
}

void TriangleMesh::append_parts(const TriangleMesh& other) {
  if (other.triangles.empty()) return;
  const int offset = static_cast<int>(vertices.size());
  const std::size_t first = triangles.size();
  if (!triangles.empty()) part_starts.push_back(first);
  for (const std::size_t start : other.part_starts) part_starts.push_back(first + start);
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  for (const auto& t : other.triangles) triangles.push_back(t + Eigen::Vector3i::Constant(offset));
}

TriangleMesh convex_hull(const std::vector<Eigen::Vector3f>& points) {
  std::vector<Eigen::Vector3d> p;
  p.reserve(points.size());
  Eigen::AlignedBox3d box;
  for (const auto& v : points) {
    p.push_back(v.cast<double>());
    box.extend(p.back());
  }
  if (p.size() < 4) return {};
  const double eps = 1e-6 * std::max(box.sizes().norm(), std::numeric_limits<double>::min());
  // The first tetrahedron: extreme points that span a volume.
  const auto farthest = [&](auto&& distance) {
    std::size_t best = 0;
    for (std::size_t i = 1; i < p.size(); ++i) {
      if (distance(p[i]) > distance(p[best])) best = i;
    }
    return best;
  };
  const std::size_t i0 = farthest([&](const Eigen::Vector3d& q) { return -q.x(); });
  const std::size_t i1 = farthest([&](const Eigen::Vector3d& q) { return (q - p[i0]).norm(); });
  const Eigen::Vector3d axis = (p[i1] - p[i0]).normalized();
  const std::size_t i2 = farthest([&](const Eigen::Vector3d& q) { return (q - p[i0]).cross(axis).norm(); });
  const Eigen::Vector3d normal = (p[i1] - p[i0]).cross(p[i2] - p[i0]);
  if (normal.norm() <= eps * (p[i1] - p[i0]).norm()) return {};
  const Eigen::Vector3d unit_normal = normal.normalized();
  const std::size_t i3 = farthest([&](const Eigen::Vector3d& q) { return std::abs((q - p[i0]).dot(unit_normal)); });
  if (std::abs((p[i3] - p[i0]).dot(unit_normal)) <= eps) return {};

  struct Face {
    std::array<int, 3> v;
    Eigen::Vector3d n;  ///< unit outward normal
    double d;           ///< n . x = d on the face
    bool alive = true;
  };
  std::vector<Face> faces;
  const Eigen::Vector3d inside = 0.25 * (p[i0] + p[i1] + p[i2] + p[i3]);
  const auto add_face = [&](int a, int b, int c) {
    Face f{{a, b, c}, (p[b] - p[a]).cross(p[c] - p[a]), 0};
    const double length = f.n.norm();
    if (length > 0) f.n /= length;
    f.d = f.n.dot(p[a]);
    faces.push_back(f);
  };
  const int t[4] = {static_cast<int>(i0), static_cast<int>(i1), static_cast<int>(i2), static_cast<int>(i3)};
  for (const auto& [a, b, c] : {std::array<int, 3>{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}}) {
    // Turned so that the tetrahedron's centre is behind every face.
    const Eigen::Vector3d n = (p[t[b]] - p[t[a]]).cross(p[t[c]] - p[t[a]]);
    if (n.dot(inside - p[t[a]]) < 0) {
      add_face(t[a], t[b], t[c]);
    } else {
      add_face(t[a], t[c], t[b]);
    }
  }
  // Each further point outside the hull replaces the faces it sees by a cone from the horizon.
  std::set<std::pair<int, int>> visible_edges;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const int q = static_cast<int>(i);
    if (q == t[0] || q == t[1] || q == t[2] || q == t[3]) continue;
    visible_edges.clear();
    std::vector<std::size_t> visible;
    for (std::size_t f = 0; f < faces.size(); ++f) {
      if (faces[f].alive && faces[f].n.dot(p[i]) - faces[f].d > eps) visible.push_back(f);
    }
    if (visible.empty()) continue;
    for (const std::size_t f : visible) {
      faces[f].alive = false;
      for (int k = 0; k < 3; ++k) visible_edges.emplace(faces[f].v[k], faces[f].v[(k + 1) % 3]);
    }
    for (const auto& [a, b] : visible_edges) {
      if (visible_edges.count({b, a}) == 0) add_face(a, b, q);  // a horizon edge
    }
  }
  TriangleMesh hull;
  std::map<int, int> index;
  for (const Face& f : faces) {
    if (!f.alive) continue;
    Eigen::Vector3i tri;
    for (int k = 0; k < 3; ++k) {
      const auto [it, added] = index.try_emplace(f.v[k], static_cast<int>(hull.vertices.size()));
      if (added) hull.vertices.push_back(points[static_cast<std::size_t>(f.v[k])]);
      tri[k] = it->second;
    }
    hull.triangles.push_back(tri);
  }
  return hull;
}

tl::expected<ContactMesh, std::string> closed_for_contact(const TriangleMesh& mesh) {
  ContactMesh out;
  const std::size_t n = mesh.part_count();
  if (n == 0) return tl::make_unexpected(std::string("the mesh has no triangles"));
  std::size_t hulls = 0, flat = 0, open_edges = 0;
  for (std::size_t k = 0; k < n; ++k) {
    TriangleMesh part = mesh.part(k);
    if (!part.is_closed()) {
      const std::size_t open = part.open_edge_count();
      part = convex_hull(part.vertices);
      if (part.triangles.empty()) {
        ++flat;
        continue;
      }
      ++hulls;
      open_edges += open;
    }
    out.mesh.append_parts(part);
  }
  const auto parts = [&](std::size_t count) {
    return n == 1 ? std::string() : std::to_string(count) + " of its " + std::to_string(n) + " parts ";
  };
  if (out.mesh.triangles.empty()) {
    return tl::make_unexpected(std::string(n == 1 ? "the mesh is" : "every part is") +
                               " open and flat (no volume, so no convex hull to use for contact)");
  }
  if (hulls > 0) {
    out.repair = parts(hulls) + "not closed (" + std::to_string(open_edges) + " open edges): " +
                 (n == 1 ? "its convex hull is" : "their convex hulls are") + " used for contact";
  }
  if (flat > 0) {
    if (!out.repair.empty()) out.repair += "; ";
    out.repair += parts(flat) + "open and flat: left out of contact";
  }
  return out;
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

TriangleMesh make_mug(float radius, float height, float wall, float bottom, float handle_reach, int segments) {
  // The outer wall has two holes, one segment wide and `wall` high, at 30 % and 80 % of the
  // height on +x; the handle is a tube of that cross-section joining them along half an ellipse.
  const float h = 0.5f * height, inner = radius - wall;
  const float z_low = -h + 0.3f * height, z_high = -h + 0.8f * height;
  const std::vector<Eigen::Vector2f> profile = {{0, -h},
                                                {radius, -h},
                                                {radius, z_low - 0.5f * wall},
                                                {radius, z_low + 0.5f * wall},
                                                {radius, z_high - 0.5f * wall},
                                                {radius, z_high + 0.5f * wall},
                                                {radius, h},
                                                {inner, h},
                                                {inner, -h + bottom},
                                                {0, -h + bottom}};
  constexpr size_t kLowHole = 2, kHighHole = 4;                         // profile edges
  Lathe lathe(profile, segments, -kPi / static_cast<float>(segments));  // segment 0 centred on +x
  const auto hole = [&](size_t i) {
    return std::vector<int>{lathe.vertex(i, 0), lathe.vertex(i, 1), lathe.vertex(i + 1, 1), lathe.vertex(i + 1, 0)};
  };
  const std::vector<int> low = hole(kLowHole), high_hole = hole(kHighHole);
  // The tube's sections at t in (0, pi): centre on the half ellipse, corners +-half_width along y
  // and +-wall/2 along the path's normal in the xz plane (up at the low hole, down at the high).
  const float x0 = radius * std::cos(kPi / static_cast<float>(segments));
  const float half_width = radius * std::sin(kPi / static_cast<float>(segments));
  const float zc = 0.5f * (z_low + z_high), rz = 0.5f * (z_high - z_low);
  constexpr int kSections = 6;
  TriangleMesh& m = lathe.mesh();
  std::vector<int> previous = low;
  for (int k = 1; k < kSections; ++k) {
    const float t = kPi * static_cast<float>(k) / kSections;
    const Eigen::Vector3f centre(x0 + handle_reach * std::sin(t), 0, zc - rz * std::cos(t));
    const Eigen::Vector3f normal = Eigen::Vector3f(-rz * std::sin(t), 0, handle_reach * std::cos(t)).normalized();
    std::vector<int> section;
    constexpr std::array<std::pair<float, float>, 4> kCorners = {{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}};
    for (const auto& [y, n] : kCorners) {
      section.push_back(static_cast<int>(m.vertices.size()));
      m.vertices.push_back(centre + Eigen::Vector3f(0, y * half_width, 0) + n * 0.5f * wall * normal);
    }
    join_loops(m, previous, section);
    previous = std::move(section);
  }
  join_loops(m, previous, {high_hole[3], high_hole[2], high_hole[1], high_hole[0]});
  return std::move(lathe)
      .surface([&](size_t i, int s) { return s == 0 && (i == kLowHole || i == kHighHole); })
      .centred();
}

TriangleMesh make_bowl(float radius, float height, float wall, int rings, int segments) {
  if (!(height > radius - wall && height <= radius)) {
    throw std::invalid_argument("make_bowl: needs radius - wall < height <= radius");
  }
  // Profile: the flat base, the outer sphere up to the rim (angles from the bottom pole), the rim,
  // the inner sphere down to its bottom pole.
  const float inner = radius - wall, base_angle = std::acos(height / radius);
  std::vector<Eigen::Vector2f> profile = {{0, -height}};
  for (int k = 0; k <= rings; ++k) {
    const float a = base_angle + (kPi / 2 - base_angle) * static_cast<float>(k) / static_cast<float>(rings);
    profile.emplace_back(radius * std::sin(a), -radius * std::cos(a));
  }
  for (int k = rings; k >= 0; --k) {
    const float a = kPi / 2 * static_cast<float>(k) / static_cast<float>(rings);
    profile.emplace_back(inner * std::sin(a), -inner * std::cos(a));
  }
  return Lathe(profile, segments, 0).surface().centred();
}

TriangleMesh make_l_shape(const Eigen::Vector2f& size, float bar_width, float thickness, float max_edge) {
  const float w = bar_width;
  return extrude_rectangles({Eigen::AlignedBox2f(Eigen::Vector2f(0, 0), Eigen::Vector2f(size.x(), w)),
                             Eigen::AlignedBox2f(Eigen::Vector2f(0, 0), Eigen::Vector2f(w, size.y()))},
                            thickness, max_edge);
}

TriangleMesh make_t_shape(const Eigen::Vector2f& size, float bar_width, float thickness, float max_edge) {
  const float a = 0.5f * size.x(), y = size.y(), w = bar_width;
  return extrude_rectangles({Eigen::AlignedBox2f(Eigen::Vector2f(-a, y - w), Eigen::Vector2f(a, y)),
                             Eigen::AlignedBox2f(Eigen::Vector2f(-0.5f * w, 0), Eigen::Vector2f(0.5f * w, y))},
                            thickness, max_edge);
}

TriangleMesh make_evolved(int complexity, uint64_t seed, float size, int subdivisions) {
  complexity = std::clamp(complexity, 0, kMaxEvolvedComplexity);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  std::normal_distribution<float> gauss(0.0f, 1.0f);
  // Level 0: a random ellipsoid (convex). Each level adds two lobes or dents (60 % lobes), with
  // amplitudes up to 0.25 + 0.07 level of the radius and angular widths narrowing from 0.8 rad.
  const Eigen::Vector3f axes(1.0f, 0.7f + 0.3f * u01(rng), 0.7f + 0.3f * u01(rng));
  struct Lobe {
    Eigen::Vector3f direction;
    float amplitude;
  };
  std::vector<Lobe> lobes;
  const float max_amplitude = 0.25f + 0.07f * static_cast<float>(complexity);
  const float width = 0.8f - 0.06f * static_cast<float>(complexity);
  for (int k = 0; k < 2 * complexity; ++k) {
    Eigen::Vector3f d(gauss(rng), gauss(rng), gauss(rng));
    const float sign = u01(rng) < 0.6f ? 1.0f : -1.0f;
    lobes.push_back({d.normalized(), sign * max_amplitude * (0.5f + 0.5f * u01(rng))});
  }
  // The radius stays >= 0.35 of the ellipsoid's: every vertex keeps its own ray from the centre.
  constexpr float kMinRadius = 0.35f;
  TriangleMesh m = make_icosphere(subdivisions);
  for (auto& v : m.vertices) {
    float factor = 1.0f;
    for (const auto& lobe : lobes) {
      const float angle = std::acos(std::clamp(v.dot(lobe.direction), -1.0f, 1.0f));
      factor += lobe.amplitude * std::exp(-0.5f * angle * angle / (width * width));
    }
    v *= std::max(factor, kMinRadius) / v.cwiseQuotient(axes).norm();
  }
  m = m.centred();
  return m.scaled(size / m.bounds().sizes().maxCoeff());
}

}  // namespace graspd::sim
