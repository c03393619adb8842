// Rotation utilities against their defining properties (Groves 2.2).
#include <gtest/gtest.h>

#include <cmath>

#include "nav/core/constants.hpp"
#include "nav/core/rotation.hpp"

using namespace navmc::nav;

namespace {
Matrix3d rot_x(double a) {
  Matrix3d R;
  R << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a);
  return R;
}
Matrix3d rot_y(double a) {
  Matrix3d R;
  R << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
  return R;
}
Matrix3d rot_z(double a) {
  Matrix3d R;
  R << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  return R;
}
}  // namespace

TEST(Rotation, SkewIsCrossProduct) {
  const Vector3d a(0.3, -1.2, 2.5), b(-0.7, 0.1, 4.0);
  EXPECT_LT((skew(a) * b - a.cross(b)).norm(), 1e-15);
}

TEST(Rotation, ExpMatchesElementaryRotations) {
  for (double ang : {1e-12, 1e-7, 1e-4, 0.3, 2.0, 3.1}) {
    EXPECT_LT((exp_so3(Vector3d(ang, 0, 0)) - rot_x(ang)).norm(), 1e-15) << ang;
    EXPECT_LT((exp_so3(Vector3d(0, ang, 0)) - rot_y(ang)).norm(), 1e-15) << ang;
    EXPECT_LT((exp_so3(Vector3d(0, 0, ang)) - rot_z(ang)).norm(), 1e-15) << ang;
  }
}

TEST(Rotation, ExpIsOrthonormalAndLogInverts) {
  const Vector3d axis = Vector3d(0.2, -0.5, 0.84).normalized();
  for (double ang : {0.0, 1e-14, 1e-9, 3e-5, 1e-4, 1.0001e-4, 0.01, 1.0, 3.0, 3.12, 3.14159}) {
    const Vector3d phi = ang * axis;
    const Matrix3d C = exp_so3(phi);
    EXPECT_LT((C * C.transpose() - Matrix3d::Identity()).norm(), 2e-15);
    EXPECT_NEAR(C.determinant(), 1.0, 1e-15);
    const Vector3d back = log_so3(C);
    // relative accuracy for tiny angles, absolute near pi
    EXPECT_LT((back - phi).norm(), std::max(1e-15, 1e-12 * ang)) << ang;
  }
}

TEST(Rotation, TinyAngleExpIsFirstOrderAccurate) {
  // For |phi| = 1e-10, C - I = [phi x] to 1e-20: the series keeps it.
  const Vector3d phi(1e-10, -2e-10, 3e-10);
  const Matrix3d D = exp_so3(phi) - Matrix3d::Identity();
  EXPECT_LT((D - skew(phi)).norm(), 1e-19);
}

TEST(Rotation, EulerRoundTripAndComposition) {
  const Vector3d rpy(0.3, -0.4, 2.5);
  const Matrix3d C = euler_to_dcm(rpy);
  EXPECT_LT((C - rot_z(rpy.z()) * rot_y(rpy.y()) * rot_x(rpy.x())).norm(), 1e-15);
  EXPECT_LT((dcm_to_euler(C) - rpy).norm(), 1e-14);
}

TEST(Rotation, QuaternionRoundTripIsHamilton) {
  const Matrix3d C = euler_to_dcm(Vector3d(0.1, 0.2, -2.9));
  const Eigen::Quaterniond q = dcm_to_quat(C);
  EXPECT_GE(q.w(), 0.0);
  EXPECT_LT((quat_to_dcm(q) - C).norm(), 1e-15);
  // Hamilton: rotation by angle a about z has q = (cos a/2, 0, 0, sin a/2).
  const Eigen::Quaterniond qz = dcm_to_quat(rot_z(0.5));
  EXPECT_NEAR(qz.w(), std::cos(0.25), 1e-15);
  EXPECT_NEAR(qz.z(), std::sin(0.25), 1e-15);
}

TEST(Rotation, OrthonormalizeRestoresRotation) {
  Matrix3d C = euler_to_dcm(Vector3d(0.5, 0.1, 1.0));
  C(0, 1) += 1e-6;
  const Matrix3d R = orthonormalize(C);
  EXPECT_LT((R * R.transpose() - Matrix3d::Identity()).norm(), 1e-14);
}
