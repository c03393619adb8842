// Truth profiles in Groves' CSV format (his MATLAB software's Profile_*.csv):
// no header, one row per epoch,
//   time [s], latitude [deg], longitude [deg], height [m],
//   v_N, v_E, v_D [m/s], roll, pitch, yaw [deg]
// Reading, writing, and the kinematic source that interpolates a profile to
// any IMU rate:
//  - velocity: a natural cubic spline through the rows' NED velocities (C2, so
//    the specific force is continuous; at the rows it is the row's value);
//  - attitude: on each interval C_b_n(t) = C_i exp(rho(s)), rho a cubic
//    Hermite in the rotation vector from row i to row i+1, with the body rates
//    at the rows from three-point differences; C1 (the angular rate is
//    continuous) and equal to the row's attitude at the rows;
//  - position: only the first row's is used; the truth integrates the
//    interpolated velocity (kinematics.hpp). For a profile written from a
//    navmc truth at the same rate this reproduces the truth at the rows to
//    rounding; for Groves' profiles the integrated positions differ from the
//    file's by what their own integration and 12-digit rounding left
//    (measured: 5.6e-6 m over Profile_1's 60 s, 1.2e-3 m over Profile_2's 175 s).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sim/trajectory/kinematics.hpp"

namespace navmc::sim {

struct ProfileRow {
  double time = 0.0;                 // [s]
  nav::Geodetic position;            // [rad, rad, m]
  Vector3d v_eb_n = Vector3d::Zero();  // [m/s]
  Vector3d euler = Vector3d::Zero();   // roll, pitch, yaw [rad]
  int line = 0;                      // 1-based line in the file
};

struct Profile {
  std::string path;
  std::vector<ProfileRow> rows;
  double span() const { return rows.empty() ? 0.0 : rows.back().time - rows.front().time; }
};

/// Reads and checks a profile (10 numbers per row, strictly increasing time,
/// at least 2 rows, |latitude| <= 90 deg, |pitch| <= 90 deg; blank lines and
/// lines starting with '#' are skipped). Errors: TrajectoryError with where =
/// "file" and message "<path>:<line>: <reason>".
Profile load_profile_csv(const std::string& path);

/// Writes epochs 0, stride, 2 stride, ... of a truth in the same format
/// (shortest round-trip decimal representation, so reading it back is exact).
void write_profile_csv(const Truth& truth, const std::string& path, std::int64_t stride = 1);

class ProfileSource final : public KinematicSource {
 public:
  explicit ProfileSource(const Profile& profile);
  /// t is measured from the first row's time.
  KinematicSample sample(double t) const override;
  double span() const { return times_.back(); }
  nav::Geodetic start() const { return start_; }

 private:
  std::vector<double> times_;     // relative to the first row
  std::vector<Vector3d> v_;       // knot velocities
  std::vector<Vector3d> m_;       // spline second derivatives
  std::vector<Matrix3d> C_;       // knot attitudes C_b_n
  std::vector<Vector3d> delta_;   // rotation vector from knot i to i+1 (body axes)
  std::vector<Vector3d> w_;       // body rate relative to NED at the knots
  nav::Geodetic start_;
};

}  // namespace navmc::sim
