// The camera model and rigid-transform helpers every component relies on (common/geometry.hpp).
#include <array>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "graspd/common/geometry.hpp"

namespace graspd {
namespace {

PinholeCamera test_camera() {
  const double k[9] = {525.0, 0.0, 319.5, 0.0, 520.0, 239.5, 0.0, 0.0, 1.0};
  return PinholeCamera::from_k(640, 480, k);
}

Eigen::Isometry3d test_pose() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(-1.1, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.4, -0.25, 1.3);
  return T;
}

// from_k reads fx, fy, cx, cy from their row-major positions and k() writes them back there.
TEST(PinholeCamera, FromKAndKRoundTrip) {
  const PinholeCamera c = test_camera();
  EXPECT_EQ(c.width, 640);
  EXPECT_EQ(c.height, 480);
  EXPECT_DOUBLE_EQ(c.fx, 525.0);
  EXPECT_DOUBLE_EQ(c.fy, 520.0);
  EXPECT_DOUBLE_EQ(c.cx, 319.5);
  EXPECT_DOUBLE_EQ(c.cy, 239.5);
  const std::array<double, 9> expected{525.0, 0.0, 319.5, 0.0, 520.0, 239.5, 0.0, 0.0, 1.0};
  EXPECT_EQ(c.k(), expected);
}

// The principal point deprojects onto the optical axis, and a pixel offset scales with depth / f.
TEST(PinholeCamera, DeprojectKnownPixels) {
  const PinholeCamera c = test_camera();
  const Eigen::Vector3d axis = c.deproject(319.5, 239.5, 0.8);
  EXPECT_NEAR(axis.x(), 0.0, 1e-12);
  EXPECT_NEAR(axis.y(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(axis.z(), 0.8);
  // 105 px right of cx at 1 m with fx 525 = 0.2 m right (x right, y down in the optical frame).
  const Eigen::Vector3d p = c.deproject(319.5 + 105.0, 239.5 - 52.0, 1.0);
  EXPECT_NEAR(p.x(), 0.2, 1e-12);
  EXPECT_NEAR(p.y(), -0.1, 1e-12);
  EXPECT_DOUBLE_EQ(p.z(), 1.0);
}

// project() inverts deproject() for any pixel and positive depth.
TEST(PinholeCamera, ProjectInvertsDeproject) {
  const PinholeCamera c = test_camera();
  for (const auto& [u, v, z] : {std::array<double, 3>{0.0, 0.0, 0.3}, std::array<double, 3>{639.0, 479.0, 1.5},
                                std::array<double, 3>{100.25, 400.75, 0.9}}) {
    const Eigen::Vector3d p = c.deproject(u, v, z);
    EXPECT_DOUBLE_EQ(p.z(), z);
    const Eigen::Vector2d uv = c.project(p);
    EXPECT_NEAR(uv.x(), u, 1e-9);
    EXPECT_NEAR(uv.y(), v, 1e-9);
  }
}

// contains() is the half-open image rectangle [0, width) x [0, height).
TEST(PinholeCamera, ContainsIsHalfOpen) {
  const PinholeCamera c = test_camera();
  EXPECT_TRUE(c.contains(0, 0));
  EXPECT_TRUE(c.contains(639.9, 479.9));
  EXPECT_FALSE(c.contains(640, 10));
  EXPECT_FALSE(c.contains(10, 480));
  EXPECT_FALSE(c.contains(-0.1, 10));
}

// Row-major order: element (r, c) is m16[4 r + c]; translation is the last column.
TEST(RowMajor, LayoutIsRowMajor) {
  const double m16[16] = {0, -1, 0, 0.1,  //
                          1, 0, 0, 0.2,   //
                          0, 0, 1, 0.3,   //
                          0, 0, 0, 1};
  const Eigen::Isometry3d T = isometry_from_row_major(m16);
  EXPECT_DOUBLE_EQ(T.linear()(0, 1), -1.0);
  EXPECT_DOUBLE_EQ(T.linear()(1, 0), 1.0);
  EXPECT_TRUE(T.translation().isApprox(Eigen::Vector3d(0.1, 0.2, 0.3)));
  // The base-frame image of the camera x axis is the first column: +y here.
  EXPECT_TRUE((T.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY()));
}

// to_row_major followed by from_row_major reproduces the transform exactly.
TEST(RowMajor, RoundTrip) {
  const Eigen::Isometry3d T = test_pose();
  double m16[16];
  isometry_to_row_major(T, m16);
  EXPECT_DOUBLE_EQ(m16[3], 0.4);
  EXPECT_DOUBLE_EQ(m16[7], -0.25);
  EXPECT_DOUBLE_EQ(m16[11], 1.3);
  EXPECT_DOUBLE_EQ(m16[12], 0.0);
  EXPECT_DOUBLE_EQ(m16[15], 1.0);
  const Eigen::Isometry3d back = isometry_from_row_major(m16);
  EXPECT_TRUE(back.matrix().isApprox(T.matrix(), 1e-15));
}

TEST(RigidTransformError, AcceptsIdentityAndRotation) {
  EXPECT_FALSE(rigid_transform_error(Eigen::Matrix4d::Identity()).has_value());
  const auto why = rigid_transform_error(test_pose().matrix());
  EXPECT_FALSE(why.has_value()) << *why;
}

TEST(RigidTransformError, RejectsNaN) {
  Eigen::Matrix4d m = test_pose().matrix();
  m(1, 3) = std::numeric_limits<double>::quiet_NaN();
  const auto why = rigid_transform_error(m);
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("NaN"), std::string::npos) << *why;
}

TEST(RigidTransformError, RejectsScaledRotation) {
  Eigen::Matrix4d m = test_pose().matrix();
  m.topLeftCorner<3, 3>() *= 1.1;
  const auto why = rigid_transform_error(m);
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("orthonormal"), std::string::npos) << *why;
}

// A mirror is orthonormal but not a rotation: it must be caught by the determinant.
TEST(RigidTransformError, RejectsReflection) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(2, 2) = -1;
  const auto why = rigid_transform_error(m);
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("reflection"), std::string::npos) << *why;
}

TEST(RigidTransformError, RejectsBadLastRow) {
  Eigen::Matrix4d m = test_pose().matrix();
  m(3, 0) = 0.5;
  const auto why = rigid_transform_error(m);
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("last row"), std::string::npos) << *why;
  m(3, 0) = 0;
  m(3, 3) = 2;
  EXPECT_TRUE(rigid_transform_error(m).has_value());
}

// Within tol is accepted, beyond it rejected.
TEST(RigidTransformError, HonoursTolerance) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(0, 0) = 1.0 + 1e-5;
  EXPECT_FALSE(rigid_transform_error(m).has_value());
  EXPECT_TRUE(rigid_transform_error(m, 1e-7).has_value());
}

// rotation_from_xz puts x and z in columns 0 and 2 and completes a right-handed frame y = z x x.
TEST(RotationFromXz, BuildsRightHandedFrame) {
  const Eigen::Vector3d x(0, 1, 0), z(0, 0, -1);  // close along base y, approach straight down
  const Eigen::Matrix3d R = rotation_from_xz(x, z);
  EXPECT_TRUE(R.col(0).isApprox(x));
  EXPECT_TRUE(R.col(2).isApprox(z));
  EXPECT_TRUE(R.col(1).isApprox(Eigen::Vector3d(1, 0, 0)));  // (0,0,-1) x (0,1,0) = (1,0,0)
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  EXPECT_TRUE((R.transpose() * R).isApprox(Eigen::Matrix3d::Identity()));

  // Any rotation is recovered from its own x and z columns.
  const Eigen::Matrix3d Q = test_pose().linear();
  EXPECT_TRUE(rotation_from_xz(Q.col(0), Q.col(2)).isApprox(Q, 1e-12));
}

}  // namespace
}  // namespace graspd
