#include "nav/gnss/least_squares.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>

namespace navmc::nav {

namespace {
using Eigen::Vector3d;
using Vector4d = Eigen::Vector4d;
using Matrix4d = Eigen::Matrix4d;
using RowVector4d = Eigen::RowVector4d;

/// Solves N dx = b and returns P = N^-1; false when N is not positive definite.
bool solve_normal(const Matrix4d& N, const Vector4d& b, Vector4d& dx, Matrix4d& P) {
  const Eigen::LLT<Matrix4d> llt(N);
  if (llt.info() != Eigen::Success) return false;
  dx = llt.solve(b);
  P = llt.solve(Matrix4d::Identity());
  return dx.allFinite() && P.allFinite();
}
}  // namespace

LeastSquaresFix least_squares_fix(const SatelliteSet& sats, const RangingMeasurements& z, const RangingVariances& var,
                                  const LeastSquaresGuess& guess, const LeastSquaresOptions& options) {
  if (sats.count != z.count || sats.count < 0 || sats.count > kMaxSatellites)
    throw std::invalid_argument("least_squares_fix: satellite and measurement counts differ or are out of range");
  LeastSquaresFix fix;
  fix.r_ea_e = guess.r_ea_e;
  fix.v_ea_e = guess.v_ea_e;
  fix.clock_offset = guess.clock_offset;
  fix.clock_drift = guess.clock_drift;
  fix.satellites = sats.count;
  if (sats.count < 4) return fix;

  // Position and clock offset: Gauss-Newton on the pseudo-ranges, Groves (9.35) weighted.
  Vector4d x;
  x << guess.r_ea_e, guess.clock_offset;
  Matrix4d P = Matrix4d::Zero();
  bool converged = false;
  for (int it = 0; it < options.max_iterations && !converged; ++it) {
    Matrix4d N = Matrix4d::Zero();
    Vector4d b = Vector4d::Zero();
    const Vector3d r = x.head<3>();
    for (int j = 0; j < sats.count; ++j) {
      const RangingPrediction p = predict_ranging(sats.sat[j], r, Vector3d::Zero(), x(3), 0.0);
      RowVector4d h;
      h << p.d_rho_d_r, RangingPrediction::d_rho_d_clock;  // Groves (9.144)
      const double w = 1.0 / var.pseudorange[j];
      N.noalias() += h.transpose() * (w * h);
      b.noalias() += h.transpose() * (w * (z.pseudorange[j] - p.pseudorange));
    }
    Vector4d dx;
    if (!solve_normal(N, b, dx, P)) return fix;
    x += dx;
    fix.iterations = it + 1;
    converged = dx.norm() < options.tolerance;
  }
  fix.r_ea_e = x.head<3>();
  fix.clock_offset = x(3);
  if (!converged || !x.allFinite()) return fix;

  // P at the solution (the last step was below tolerance: H there and at x differ negligibly,
  // but evaluate it at x so that P belongs to the reported fix).
  {
    Matrix4d N = Matrix4d::Zero();
    for (int j = 0; j < sats.count; ++j) {
      const RangingPrediction p = predict_ranging(sats.sat[j], fix.r_ea_e, Vector3d::Zero(), 0.0, 0.0);
      RowVector4d h;
      h << p.d_rho_d_r, RangingPrediction::d_rho_d_clock;
      N.noalias() += h.transpose() * (h / var.pseudorange[j]);
    }
    Vector4d unused;
    if (!solve_normal(N, Vector4d::Zero(), unused, P)) return fix;
  }

  // Velocity and clock drift: linear at the fixed position, one exact step.
  Matrix4d Nv = Matrix4d::Zero();
  Vector4d bv = Vector4d::Zero();
  for (int j = 0; j < sats.count; ++j) {
    const RangingPrediction p = predict_ranging(sats.sat[j], fix.r_ea_e, guess.v_ea_e, 0.0, guess.clock_drift);
    RowVector4d h;
    h << p.d_rate_d_v, RangingPrediction::d_rate_d_drift;
    const double w = 1.0 / var.pseudo_range_rate[j];
    Nv.noalias() += h.transpose() * (w * h);
    bv.noalias() += h.transpose() * (w * (z.pseudo_range_rate[j] - p.pseudo_range_rate));
  }
  Vector4d dy;
  Matrix4d Pv;
  if (!solve_normal(Nv, bv, dy, Pv)) return fix;
  fix.v_ea_e = guess.v_ea_e + dy.head<3>();
  fix.clock_drift = guess.clock_drift + dy(3);
  fix.P_position_clock = P;
  fix.P_velocity_drift = Pv;
  fix.converged = true;
  return fix;
}

LeastSquaresSensitivity least_squares_sensitivity(const SatelliteSet& sats, const Vector3d& r_ea_e,
                                                  const Vector3d& v_ea_e, const RangingVariances& var) {
  if (sats.count < 0 || sats.count > kMaxSatellites)
    throw std::invalid_argument("least_squares_sensitivity: satellite count out of range");
  LeastSquaresSensitivity out;
  if (sats.count < 4) return out;
  Eigen::Matrix<double, kMaxSatellites, 4> H = Eigen::Matrix<double, kMaxSatellites, 4>::Zero(), Hv = H;
  Eigen::Matrix<double, kMaxSatellites, 3> D = Eigen::Matrix<double, kMaxSatellites, 3>::Zero();  // d rho_dot / d r
  Matrix4d N = Matrix4d::Zero(), Nv = Matrix4d::Zero();
  for (int j = 0; j < sats.count; ++j) {
    const RangingPrediction p = predict_ranging(sats.sat[j], r_ea_e, v_ea_e, 0.0, 0.0);
    H.row(j) << p.d_rho_d_r, RangingPrediction::d_rho_d_clock;     // Groves (9.144)
    D.row(j) = p.d_rate_d_r;
    Hv.row(j) << p.d_rate_d_v, RangingPrediction::d_rate_d_drift;
    N.noalias() += H.row(j).transpose() * (H.row(j) / var.pseudorange[j]);
    Nv.noalias() += Hv.row(j).transpose() * (Hv.row(j) / var.pseudo_range_rate[j]);
  }
  const Vector4d zero = Vector4d::Zero();
  Vector4d unused;
  if (!solve_normal(N, zero, unused, out.P_position_clock) || !solve_normal(Nv, zero, unused, out.P_velocity_drift))
    return out;
  for (int j = 0; j < sats.count; ++j) {
    out.position_clock.col(j) = out.P_position_clock * H.row(j).transpose() / var.pseudorange[j];
    out.velocity_drift.col(j) = out.P_velocity_drift * Hv.row(j).transpose() / var.pseudo_range_rate[j];
  }
  // the range rates predicted at r_ea_e + dr: rho_dot_j + D_j dr, so the solution moves by -velocity_drift D dr
  out.velocity_drift_per_position = -out.velocity_drift * D;
  out.valid = true;
  return out;
}

}  // namespace navmc::nav
