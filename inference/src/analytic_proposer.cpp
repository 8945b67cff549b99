#include "graspd/inference/analytic_proposer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <Eigen/Eigenvalues>

#include "graspd/inference/nms.hpp"

#include <opencv2/imgproc.hpp>

namespace graspd::inference {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

inline bool valid(const cv::Vec3f& p) { return !std::isnan(p[0]); }
inline Eigen::Vector3f vec(const cv::Vec3f& p) { return {p[0], p[1], p[2]}; }

/// The image of the planes through the camera centre tangent to a circle of `radius` around
/// (lateral, depth) in one image axis: the pixel range [lo, hi] along that axis (the whole axis
/// when the camera is inside the circle).
std::pair<int, int> tangent_range(double lateral, double depth, double radius, double f, double c, int size) {
  const double distance = std::hypot(lateral, depth);
  if (distance <= radius || depth <= 0) return {0, size - 1};
  const double centre = std::atan2(lateral, depth), half = std::asin(radius / distance);
  const auto pixel = [&](double angle) {
    if (angle >= M_PI / 2) return static_cast<double>(size - 1);
    if (angle <= -M_PI / 2) return 0.0;
    return std::clamp(c + f * std::tan(angle), 0.0, static_cast<double>(size - 1));
  };
  return {static_cast<int>(std::floor(pixel(centre - half))), static_cast<int>(std::ceil(pixel(centre + half)))};
}

/// The pixel window that holds the image of every point within `radius` of `centre` (camera
/// frame): the exact bounding box of the sphere's image.
cv::Rect window_for(const PinholeCamera& cam, const Eigen::Vector3f& centre, double radius) {
  const auto [u0, u1] = tangent_range(centre.x(), centre.z(), radius, cam.fx, cam.cx, cam.width);
  const auto [v0, v1] = tangent_range(centre.y(), centre.z(), radius, cam.fy, cam.cy, cam.height);
  return cv::Rect(u0, v0, u1 - u0 + 1, v1 - v0 + 1) & cv::Rect(0, 0, cam.width, cam.height);
}

/// A neighbour of the contact: its offset from the contact and that offset along the closing axis.
struct Neighbour {
  Eigen::Vector3f d;
  float a;            // along the closing axis
  bool same_segment;  // on the contact's convex segment
};

/// Union-find over pixel indices.
struct DisjointSets {
  std::vector<int> parent;
  explicit DisjointSets(int n) : parent(static_cast<size_t>(n)) {
    for (int i = 0; i < n; ++i) parent[static_cast<size_t>(i)] = i;
  }
  int find(int i) {
    while (parent[static_cast<size_t>(i)] != i) {
      parent[static_cast<size_t>(i)] = parent[static_cast<size_t>(parent[static_cast<size_t>(i)])];
      i = parent[static_cast<size_t>(i)];
    }
    return i;
  }
  void join(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[static_cast<size_t>(std::max(a, b))] = std::min(a, b);
  }
};

}  // namespace

SurfaceMaps compute_surface_maps(const cv::Mat1f& depth, const PinholeCamera& camera, int radius, double max_jump) {
  SurfaceMaps maps;
  maps.points.create(depth.size());
  maps.normals.create(depth.size());
  maps.normals.setTo(cv::Vec3f(kNaN, kNaN, kNaN));
  const float fx = static_cast<float>(camera.fx), fy = static_cast<float>(camera.fy);
  const float cx = static_cast<float>(camera.cx), cy = static_cast<float>(camera.cy);
#pragma omp parallel for schedule(static)
  for (int v = 0; v < depth.rows; ++v) {
    const float* z = depth.ptr<float>(v);
    cv::Vec3f* p = maps.points.ptr<cv::Vec3f>(v);
    for (int u = 0; u < depth.cols; ++u) {
      p[u] = std::isnan(z[u]) ? cv::Vec3f(kNaN, kNaN, kNaN)
                              : cv::Vec3f((static_cast<float>(u) - cx) * z[u] / fx, (static_cast<float>(v) - cy) * z[u] / fy, z[u]);
    }
  }
  const float jump = static_cast<float>(max_jump);
  const int r = radius;
#pragma omp parallel for schedule(static)
  for (int v = r; v < depth.rows - r; ++v) {
    cv::Vec3f* n = maps.normals.ptr<cv::Vec3f>(v);
    for (int u = r; u < depth.cols - r; ++u) {
      const float z0 = depth(v, u), zl = depth(v, u - r), zr = depth(v, u + r), zu = depth(v - r, u),
                  zd = depth(v + r, u);
      if (std::isnan(z0) || std::isnan(zl) || std::isnan(zr) || std::isnan(zu) || std::isnan(zd)) continue;
      if (std::abs(zr - 2 * z0 + zl) > jump || std::abs(zd - 2 * z0 + zu) > jump) continue;
      const Eigen::Vector3f du = vec(maps.points(v, u + r)) - vec(maps.points(v, u - r));
      const Eigen::Vector3f dv = vec(maps.points(v + r, u)) - vec(maps.points(v - r, u));
      Eigen::Vector3f normal = du.cross(dv);
      const float len = normal.norm();
      if (len < 1e-12f) continue;
      normal /= len;
      if (normal.dot(vec(maps.points(v, u))) > 0) normal = -normal;  // face the camera
      n[u] = cv::Vec3f(normal.x(), normal.y(), normal.z());
    }
  }
  return maps;
}

void label_convex_segments(SurfaceMaps& maps, double max_jump, double concavity_tolerance, double min_thickness) {
  const int rows = maps.points.rows, cols = maps.points.cols;
  DisjointSets sets(rows * cols);
  const float tol = static_cast<float>(concavity_tolerance), jump = static_cast<float>(max_jump);
  const auto joinable = [&](int v0, int u0, int v1, int u1) {
    const cv::Vec3f& n0 = maps.normals(v0, u0);
    const cv::Vec3f& n1 = maps.normals(v1, u1);
    if (!valid(n0) || !valid(n1)) return false;
    const Eigen::Vector3f d = vec(maps.points(v1, u1)) - vec(maps.points(v0, u0));
    if (std::abs(d.z()) > jump) return false;
    return (vec(n1) - vec(n0)).dot(d) >= -tol * d.norm();
  };
  // The geometric tests run in parallel; the unions, cheap, run in order.
  std::vector<uint8_t> joins(static_cast<size_t>(rows * cols), 0);  // bit 0: right, bit 1: down
#pragma omp parallel for schedule(static)
  for (int v = 0; v < rows; ++v) {
    for (int u = 0; u < cols; ++u) {
      uint8_t j = 0;
      if (u + 1 < cols && joinable(v, u, v, u + 1)) j |= 1;
      if (v + 1 < rows && joinable(v, u, v + 1, u)) j |= 2;
      joins[static_cast<size_t>(v * cols + u)] = j;
    }
  }
  for (int v = 0; v < rows; ++v) {
    for (int u = 0; u < cols; ++u) {
      const uint8_t j = joins[static_cast<size_t>(v * cols + u)];
      if (j & 1) sets.join(v * cols + u, v * cols + u + 1);
      if (j & 2) sets.join(v * cols + u, (v + 1) * cols + u);
    }
  }
  maps.segments.create(rows, cols);
  maps.segments.setTo(-1);
  std::vector<int> compact(static_cast<size_t>(rows * cols), -1);  // root -> dense label
  int labels = 0;
  for (int v = 0; v < rows; ++v)
    for (int u = 0; u < cols; ++u)
      if (valid(maps.normals(v, u))) {
        int& label = compact[static_cast<size_t>(sets.find(v * cols + u))];
        if (label < 0) label = labels++;
        maps.segments(v, u) = label;
      }
  // Pixels without a normal (silhouettes, creases) join a depth-continuous labelled neighbour,
  // growing up to as many pixels as the normal stencil left out.
  std::vector<cv::Point> unlabelled;
  for (int v = 1; v < rows - 1; ++v)
    for (int u = 1; u < cols - 1; ++u)
      if (maps.segments(v, u) < 0 && valid(maps.points(v, u))) unlabelled.emplace_back(u, v);
  std::vector<std::pair<cv::Point, int>> grown;
  for (int pass = 0; pass < 4 && !unlabelled.empty(); ++pass) {
    grown.clear();
    size_t kept = 0;
    for (const cv::Point& p : unlabelled) {
      const float z = maps.points(p.y, p.x)[2];
      float best = jump;
      int best_label = -1;
      for (const auto& [dv, du] : {std::pair{0, 1}, std::pair{0, -1}, std::pair{1, 0}, std::pair{-1, 0}}) {
        const int label = maps.segments(p.y + dv, p.x + du);
        if (label < 0) continue;
        const float dz = std::abs(maps.points(p.y + dv, p.x + du)[2] - z);
        if (dz < best) {
          best = dz;
          best_label = label;
        }
      }
      if (best_label >= 0) grown.emplace_back(p, best_label);
      else unlabelled[kept++] = p;
    }
    unlabelled.resize(kept);
    for (const auto& [p, label] : grown) maps.segments(p.y, p.x) = label;
  }
  // Planes carry nothing to close on: smallest principal deviation per segment.
  struct Moments {
    double n = 0;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  };
  std::vector<Moments> moments(static_cast<size_t>(labels));
  for (int v = 0; v < rows; v += 2)  // every other pixel each way: plenty for a deviation
    for (int u = 0; u < cols; u += 2) {
      const int label = maps.segments(v, u);
      if (label < 0) continue;
      const Eigen::Vector3d p = vec(maps.points(v, u)).cast<double>();
      auto& m = moments[static_cast<size_t>(label)];
      m.n += 1;
      m.sum += p;
      m.outer += p * p.transpose();
    }
  maps.graspable.assign(moments.size(), 0);
  for (size_t i = 0; i < moments.size(); ++i) {
    const auto& m = moments[i];
    if (m.n < 10) continue;
    const Eigen::Vector3d mean = m.sum / m.n;
    const Eigen::Matrix3d cov = m.outer / m.n - mean * mean.transpose();
    const double smallest = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov, Eigen::EigenvaluesOnly).eigenvalues()(0);
    maps.graspable[i] = std::sqrt(std::max(smallest, 0.0)) >= 0.25 * min_thickness;
  }
}

cv::Mat1f smooth_depth(const cv::Mat1f& depth, int diameter_px, double depth_sigma) {
  if (diameter_px <= 0) return depth;
  // Missing readings become 0, which the range kernel keeps apart from any real surface.
  cv::Mat1f filled = depth.clone();
  cv::Mat1b missing = depth != depth;
  filled.setTo(0, missing);
  cv::Mat1f smoothed;
  cv::bilateralFilter(filled, smoothed, diameter_px, depth_sigma, 0.5 * diameter_px);
  smoothed.setTo(kNaN, missing);
  return smoothed;
}

namespace {

/// Whether the segment has points behind the contact c1 along x, within the closing region (a
/// cylinder of squared radius axis_r2 up to max_open deep): at least min_support_points of them,
/// and one at least min_width deep.
bool has_far_side(const SurfaceMaps& maps, const PinholeCamera& camera, int segment, const Eigen::Vector3f& c1,
                  const Eigen::Vector3f& x, float max_open, float axis_r2, float tol, const AnalyticConfig& cfg,
                  int stride) {
  const Eigen::Vector3f centre = c1 + 0.5f * max_open * x;
  const double r = std::sqrt(0.25 * max_open * max_open + axis_r2);
  const cv::Rect w = window_for(camera, centre, r);
  const float min_width = static_cast<float>(cfg.min_width);
  int support = 0;
  bool deep = false;
  for (int vv = w.y; vv < w.y + w.height && !(deep && support >= cfg.min_support_points); vv += stride) {
    const cv::Vec3f* row = maps.points.ptr<cv::Vec3f>(vv);
    const int* labels = maps.segments.ptr<int>(vv);
    for (int uu = w.x; uu < w.x + w.width; uu += stride) {
      if (labels[uu] != segment) continue;
      const Eigen::Vector3f d = vec(row[uu]) - c1;
      const float a = d.dot(x);
      if (a > tol && a <= max_open && (d - a * x).squaredNorm() <= axis_r2) {
        ++support;
        deep = deep || a >= min_width;
      }
    }
  }
  return support >= cfg.min_support_points && deep;
}

/// Antipodality of the far side: the far edge across the finger width (its depth along x in each of
/// `bins` bins across the band, < 0 where none) must be square to x within the friction cone (its
/// outward normal is never visible: it faces away from the camera). 1 square, 0 at the cone's
/// edge, 0.5 unknown (one bin); none outside the cone.
std::optional<float> far_side_antipodality(const float* far_edge, int bins, float half_band, float friction_angle) {
  float sb = 0, sa = 0, sbb = 0, sba = 0;
  int nb = 0;
  for (int k = 0; k < bins; ++k) {
    if (far_edge[k] < 0) continue;
    const float b = (static_cast<float>(k) + 0.5f) / bins * 2 * half_band - half_band;
    sb += b;
    sa += far_edge[k];
    sbb += b * b;
    sba += b * far_edge[k];
    ++nb;
  }
  if (nb < 2) return 0.5f;
  const float denom = nb * sbb - sb * sb;
  const float slope = denom > 1e-12f ? (nb * sba - sb * sa) / denom : 0.0f;
  const float tilt = std::atan(std::abs(slope));
  if (tilt > friction_angle) return std::nullopt;
  return 1.0f - tilt / friction_angle;
}

}  // namespace

AnalyticProposer::AnalyticProposer(const InferenceConfig& inference, const GripperConfig& gripper)
    : config_(inference), gripper_(gripper), open_(GripperGeometry::approaching(gripper)) {}

bool AnalyticProposer::evaluate(const SurfaceMaps& maps, const PinholeCamera& camera, int u, int v, int stride,
                                GraspProposal& out) const {
  const cv::Vec3f& p0 = maps.points(v, u);
  const cv::Vec3f& n0 = maps.normals(v, u);
  if (!valid(p0) || !valid(n0)) return false;
  const int segment = maps.segments(v, u);
  if (segment < 0 || !maps.graspable[static_cast<size_t>(segment)]) return false;
  const AnalyticConfig& cfg = config_.analytic;
  const float t = static_cast<float>(gripper_.finger_thickness);
  const float m = static_cast<float>(cfg.width_margin);
  const float tol = static_cast<float>(cfg.contact_tolerance);
  const float max_open = static_cast<float>(open_.opening);  // what it closes from
  const float half_fw = static_cast<float>(gripper_.finger_width / 2);
  const float tip = static_cast<float>(gripper_.fingertip_offset);
  const float back = static_cast<float>(gripper_.finger_length - gripper_.fingertip_offset);
  const float palm_depth = static_cast<float>(gripper_.palm_depth);
  const float half_pw = static_cast<float>(gripper_.palm_width / 2);
  // The width is measured over a band wider than the fingers: the observed evidence of the far
  // side (an upper rim, a top face's far edge) is often beside the fingers' own slab.
  const float half_band = half_fw + static_cast<float>(cfg.width_band);

  const Eigen::Vector3f c1 = vec(p0);
  const Eigen::Vector3f x = -vec(n0);
  const Eigen::Vector3f ray = c1.normalized();

  // Quick test over the closing region only: is there anything behind the contact to close on,
  // at least min_width deep? (A surface point whose normal noise tilts the closing axis into its
  // own surface finds support just behind the contact, never an object's far side.)
  {
    const float axis_r2 = back * back + half_fw * half_fw;
    if (!has_far_side(maps, camera, segment, c1, x, max_open, axis_r2, tol, cfg, stride)) return false;
  }

  // Gather every point the gripper could touch in any hinge rotation.
  // Fingers and palm around a TCP at most max_opening / 2 along x from the contact.
  const float reach_a = static_cast<float>(gripper_.max_opening) + t + 2 * m;
  const float reach_bc = std::max(half_pw, half_fw) + m;
  const float reach_c = back + palm_depth + m;
  const float radius = std::sqrt(reach_a * reach_a + reach_bc * reach_bc + reach_c * reach_c);
  const cv::Rect w = window_for(camera, c1, radius);
  thread_local std::vector<Neighbour> near;
  near.clear();
  for (int vv = w.y; vv < w.y + w.height; vv += stride) {
    const cv::Vec3f* row = maps.points.ptr<cv::Vec3f>(vv);
    const int* labels = maps.segments.ptr<int>(vv);
    for (int uu = w.x; uu < w.x + w.width; uu += stride) {
      if (!valid(row[uu])) continue;
      const Eigen::Vector3f d = vec(row[uu]) - c1;
      if (d.squaredNorm() > radius * radius) continue;
      near.push_back({d, d.dot(x), labels[uu] == segment});
    }
  }

  // Hinge rotations about x, ordered by how far they turn the approach away from the camera ray:
  // the first feasible one is the most aligned.
  Eigen::Vector3f e1 = ray - ray.dot(x) * x;
  if (e1.norm() < 1e-3f) e1 = x.unitOrthogonal();
  e1.normalize();
  const Eigen::Vector3f e2 = x.cross(e1);
  const float cos_max_approach = static_cast<float>(std::cos(cfg.max_approach_angle_deg * M_PI / 180.0));
  const int K = cfg.hinge_rotations;
  const float friction_angle = static_cast<float>(std::atan(cfg.friction_coefficient));
  constexpr int kBins = 6;
  // The open gripper's solid parts: the fingers keep the margin all round, the palm at its sides
  // only (an object may reach the finger roots, as it may in physics).
  GripperBox palm = open_.palm;
  palm.min.x() -= m;
  palm.max.x() += m;
  const GripperBox solids[] = {open_.near_finger.inflated(m), open_.far_finger.inflated(m), palm};

  for (int i = 0; i < K; ++i) {
    const int step = (i + 1) / 2;
    const float theta = static_cast<float>((i % 2 == 1 ? 1 : -1) * step * 2.0 * M_PI / K);
    const Eigen::Vector3f z = std::cos(theta) * e1 + std::sin(theta) * e2;
    const float alignment = z.dot(ray);
    if (alignment < cos_max_approach) continue;
    const Eigen::Vector3f y = z.cross(x);

    // Pass 1: the object between the fingers.
    int support = 0;
    float width = 0;
    bool too_wide = false;
    float far_edge[kBins];
    std::fill(far_edge, far_edge + kBins, -1.0f);
    for (const auto& n : near) {
      if (n.a <= tol || !n.same_segment) continue;
      const float b = n.d.dot(y), c = n.d.dot(z);
      if (std::abs(b) > half_band || c < -back || c > tip) continue;
      // Beside the fingers, only what the gripper passes on its way in (c < 0) tells the far side.
      if (std::abs(b) > half_fw && c > 0) continue;
      if (n.a > max_open - 2 * m) {
        too_wide = true;
        break;
      }
      ++support;
      width = std::max(width, n.a);
      const int bin = std::clamp(static_cast<int>((b + half_band) / (2 * half_band) * kBins), 0, kBins - 1);
      far_edge[bin] = std::max(far_edge[bin], n.a);
    }
    if (too_wide || support < cfg.min_support_points || width < cfg.min_width) continue;
    // Pass 2: the open gripper (the one gripper model, grown by the margin) centred on the TCP
    // must be clear, and so must what the near finger sweeps closing onto the contact; the rest
    // between the pads is the object. Measure pad coverage.
    bool collides = false;
    bool pad[kBins][kBins] = {};
    const float pad_half = std::max(tip, 0.01f);
    const GripperBox held = open_.held(width).inflated(tol);
    const GripperBox sweep = open_.near_sweep(width, m);
    for (const auto& n : near) {
      const float b = n.d.dot(y), c = n.d.dot(z);
      const Eigen::Vector3d q(n.a - 0.5 * width, b, c);  // in the grasp frame (TCP at c1 + width/2 x)
      // The near pad's contact patch once closed (at the visible contact).
      if (std::abs(n.a) <= 3 * tol && std::abs(b) <= half_fw && std::abs(c) <= pad_half) {
        const int bb = std::clamp(static_cast<int>((b + half_fw) / (2 * half_fw) * kBins), 0, kBins - 1);
        const int cc = std::clamp(static_cast<int>((c + pad_half) / (2 * pad_half) * kBins), 0, kBins - 1);
        pad[bb][cc] = true;
      }
      if (held.contains(q)) continue;
      collides = sweep.contains(q) && q.x() < -0.5 * width - tol;
      for (const auto& part : solids) collides = collides || part.contains(q);
      if (collides) break;
    }
    if (collides) continue;

    const std::optional<float> antipodal = far_side_antipodality(far_edge, kBins, half_band, friction_angle);
    if (!antipodal) continue;
    int covered = 0;
    for (auto& row : pad)
      for (bool b : row) covered += b;
    const float coverage = static_cast<float>(covered) / (kBins * kBins);
    const float width_room = std::clamp((max_open - 2 * m - width) / (0.25f * max_open), 0.0f, 1.0f);

    out.confidence = std::sqrt(coverage) * (0.5f + 0.5f * alignment) * (0.5f + 0.5f * *antipodal) *
                     (0.7f + 0.3f * width_room);
    out.width = width;
    out.u = u;
    out.v = v;
    out.contact_camera = c1.cast<double>();
    out.T_camera_grasp = Eigen::Isometry3d::Identity();
    out.T_camera_grasp.linear() = rotation_from_xz(x.cast<double>(), z.cast<double>());
    out.T_camera_grasp.translation() = (c1 + 0.5f * width * x).cast<double>();  // the TCP: contact + w/2 x
    return true;
  }
  return false;
}

std::vector<GraspProposal> AnalyticProposer::propose(const DepthInput& input) {
  const AnalyticConfig& cfg = config_.analytic;
  SurfaceMaps maps = compute_surface_maps(smooth_depth(input.depth, cfg.smoothing_px, cfg.smoothing_depth_sigma),
                                          input.camera, cfg.normal_radius_px, cfg.max_depth_jump);
  label_convex_segments(maps, cfg.max_depth_jump, cfg.concavity_tolerance, cfg.min_width);

  std::vector<cv::Point> candidates;
  for (int v = 0; v < input.depth.rows; v += cfg.sample_stride_px) {
    for (int u = 0; u < input.depth.cols; u += cfg.sample_stride_px) {
      if (!valid(maps.normals(v, u))) continue;
      const int label = maps.segments(v, u);
      if (label < 0 || !maps.graspable[static_cast<size_t>(label)]) continue;
      if (!input.target.empty() && input.target(v, u) == 0) continue;
      candidates.emplace_back(u, v);
    }
  }

  std::vector<GraspProposal> coarse(candidates.size());
  std::vector<char> ok(candidates.size(), 0);
#pragma omp parallel for schedule(dynamic, 16) num_threads(config_.threads)
  for (size_t i = 0; i < candidates.size(); ++i) {
    ok[i] = evaluate(maps, input.camera, candidates[i].x, candidates[i].y, cfg.neighbourhood_stride_px, coarse[i]);
  }
  std::vector<GraspProposal> feasible;
  for (size_t i = 0; i < coarse.size(); ++i)
    if (ok[i]) feasible.push_back(coarse[i]);
  std::sort(feasible.begin(), feasible.end(),
            [](const GraspProposal& a, const GraspProposal& b) { return a.confidence > b.confidence; });

  // Re-evaluate the best at full pixel resolution: exact width, and collisions the coarse
  // neighbourhood could have stepped over.
  const size_t refine = std::min(feasible.size(), static_cast<size_t>(config_.nms.max_proposals) + 5);
  std::vector<GraspProposal> refined(refine);
  std::vector<char> refined_ok(refine, 0);
#pragma omp parallel for schedule(dynamic, 1) num_threads(config_.threads)
  for (size_t i = 0; i < refine; ++i) {
    refined_ok[i] = evaluate(maps, input.camera, feasible[i].u, feasible[i].v, 1, refined[i]);
  }
  std::vector<GraspProposal> final_set;
  for (size_t i = 0; i < refine; ++i)
    if (refined_ok[i]) final_set.push_back(refined[i]);
  return suppress_non_maxima(std::move(final_set), config_.nms);
}

}  // namespace graspd::inference
