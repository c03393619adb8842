// Pseudo-range / range-rate model (nav/gnss/ranging.hpp) and the receiver's
// least-squares fix (nav/gnss/least_squares.hpp) on hand-built geometries:
// satellites at a radius of 26,561,750 m at chosen azimuths and elevations.
// Independent expectations:
//  - Jacobians against central differences of the model itself;
//  - the Sagnac range against the light-time equation solved here by
//    bisection in the inertial frame of arrival, with the Earth's rotation
//    written as an active rotation (not the code's C_e_I), and against the
//    first-order closed form (8.36) within its derived second-order bound;
//  - the range rate against the numerical time derivative of the range along
//    straight ECEF motion (times 1 - k, the derivative of the Sagnac term);
//  - the fix recovers the chosen truth; its Monte-Carlo error covariance
//    equals (H^T W H)^-1 built here from plain line-of-sight vectors, within
//    chi-square 99.9% bounds (seeded sim::Rng, stream::user);
//  - no heap allocation per epoch (a counting global operator new).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <vector>

#include "analysis/metrics/chi_square.hpp"
#include "nav/core/constants.hpp"
#include "nav/core/earth.hpp"
#include "nav/gnss/least_squares.hpp"
#include "nav/gnss/ranging.hpp"
#include "sim/gnss/ranging_errors.hpp"
#include "sim/random/rng.hpp"
#include "support/numerical_jacobian.hpp"

// ---- a counting global operator new (the whole test executable; counts only).
// Not inlined: GCC would otherwise pair the inlined malloc/free with
// new/delete expressions and warn (-Wmismatched-new-delete).
namespace {
std::atomic<long> g_allocations{0};
}
[[gnu::noinline]] void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void* operator new[](std::size_t n) { return operator new(n); }
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace navmc::nav {
namespace {

using units::deg;
using Vector4d = Eigen::Vector4d;
using Matrix4d = Eigen::Matrix4d;

constexpr double kOrbitRadius = 26561750.0;  // [m] (Groves' r_os)
constexpr double kC = 299792458.0;           // [m/s]
constexpr std::uint64_t kSeed = 190519;

struct AzEl {
  double az, el;  // [deg]
};
// Eight satellites, all quadrants, 10..80 deg elevation.
constexpr std::array<AzEl, 8> kSky{{{0, 80}, {45, 30}, {120, 45}, {200, 15}, {270, 60}, {320, 20}, {90, 10}, {160, 70}}};

struct Scene {
  Vector3d r_ea_e, v_ea_e;
  SatelliteSet sats;
};

// Satellite at azimuth az, elevation el from r_ea_e, on the sphere of radius
// kOrbitRadius: r_s = r_a + rho u, |r_s| = R  =>  rho = -r.u + sqrt((r.u)^2 - |r|^2 + R^2).
// Velocity: circular speed sqrt(mu / R) about a 55 deg inclined axis (inertial),
// minus the Earth-rate term w_ie x r_s (ECEF).
Scene make_scene(const Geodetic& where, int n = static_cast<int>(kSky.size())) {
  Scene s;
  s.r_ea_e = geodetic_to_ecef(where);
  s.v_ea_e = C_e_n(where.latitude, where.longitude).transpose() * Vector3d(12.0, -7.0, 0.5);
  const Matrix3d C_n_e = C_e_n(where.latitude, where.longitude).transpose();
  s.sats.count = n;
  for (int j = 0; j < n; ++j) {
    const double az = kSky[static_cast<std::size_t>(j)].az * deg, el = kSky[static_cast<std::size_t>(j)].el * deg;
    const Vector3d u = C_n_e * Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), -std::sin(el));
    const double ru = s.r_ea_e.dot(u);
    const double rho = -ru + std::sqrt(ru * ru - s.r_ea_e.squaredNorm() + kOrbitRadius * kOrbitRadius);
    SatelliteState& sat = s.sats.sat[static_cast<std::size_t>(j)];
    sat.id = j + 1;
    sat.r_es_e = s.r_ea_e + rho * u;
    const double node = 1.1 * j;
    const Vector3d axis(std::sin(55 * deg) * std::sin(node), -std::sin(55 * deg) * std::cos(node), std::cos(55 * deg));
    const Vector3d v_inertial = std::sqrt(wgs84::mu / kOrbitRadius) * axis.cross(sat.r_es_e).normalized();
    sat.v_es_e = v_inertial - Vector3d(0, 0, wgs84::omega_ie).cross(sat.r_es_e);
  }
  return s;
}

const Geodetic kLondon{51.5 * deg, -0.13 * deg, 80.0};
const Geodetic kQuito{-0.2 * deg, -78.5 * deg, 2850.0};  // near the equator: largest Sagnac terms
constexpr double kOffset = 10000.0, kDrift = 100.0;      // Groves' demo clock [m], [m/s]

RangingMeasurements exact_measurements(const Scene& s) {
  RangingMeasurements z;
  z.count = s.sats.count;
  for (int j = 0; j < s.sats.count; ++j) {
    const RangingPrediction p = predict_ranging(s.sats.sat[static_cast<std::size_t>(j)], s.r_ea_e, s.v_ea_e, kOffset, kDrift);
    z.pseudorange[static_cast<std::size_t>(j)] = p.pseudorange;
    z.pseudo_range_rate[static_cast<std::size_t>(j)] = p.pseudo_range_rate;
  }
  return z;
}

// H = [-u^T, 1] from the plain (no Sagnac) line of sight, and (H^T W H)^-1.
Matrix4d independent_covariance(const Scene& s, const std::array<double, kMaxSatellites>& var) {
  Matrix4d N = Matrix4d::Zero();
  for (int j = 0; j < s.sats.count; ++j) {
    const Vector3d u = (s.sats.sat[static_cast<std::size_t>(j)].r_es_e - s.r_ea_e).normalized();
    Eigen::RowVector4d h;
    h << -u.transpose(), 1.0;
    N += h.transpose() * h / var[static_cast<std::size_t>(j)];
  }
  return N.inverse();  // test oracle only: 4 x 4, well conditioned
}

// ---------------------------------------------------------------- ranging model

TEST(Ranging, SagnacRangeSolvesTheLightTimeEquationInTheInertialFrame) {
  // In the inertial frame aligned with ECEF at arrival, the satellite's ECEF
  // position at emission (tau earlier) sits rotated by -w_ie tau about z:
  // r_I = Rz(-w tau) r_es_e, Rz the active rotation. Solve |r_I - r_ea| = c tau.
  for (const Geodetic& g : {kLondon, kQuito}) {
    const Scene s = make_scene(g);
    for (int j = 0; j < s.sats.count; ++j) {
      const Vector3d& r_s = s.sats.sat[static_cast<std::size_t>(j)].r_es_e;
      auto f = [&](double tau) {
        const double a = -wgs84::omega_ie * tau;
        const Vector3d r_I(std::cos(a) * r_s.x() - std::sin(a) * r_s.y(), std::sin(a) * r_s.x() + std::cos(a) * r_s.y(),
                           r_s.z());
        return (r_I - s.r_ea_e).norm() - kC * tau;
      };
      double lo = 0.0, hi = 0.2;  // f(lo) > 0 > f(hi)
      for (int it = 0; it < 200; ++it) {
        const double mid = 0.5 * (lo + hi);
        (f(mid) > 0.0 ? lo : hi) = mid;
      }
      const double rho_truth = kC * 0.5 * (lo + hi);
      const GeometricRange gr = geometric_range(r_s, s.r_ea_e);
      // bisection to 2^-200 * 0.2 s; rounding of |r| ~ 2.6e7 m: ~1e-8 m
      EXPECT_NEAR(gr.range, rho_truth, 1e-6) << "satellite " << j;
      EXPECT_NEAR(gr.u_as_e.norm(), 1.0, 1e-15);
    }
  }
}

TEST(Ranging, SagnacCorrectionMatchesItsClosedFormAndIsBelow40m) {
  for (const Geodetic& g : {kLondon, kQuito}) {
    const Scene s = make_scene(g);
    const Vector3d& r_a = s.r_ea_e;
    for (int j = 0; j < s.sats.count; ++j) {
      const Vector3d& r_s = s.sats.sat[static_cast<std::size_t>(j)].r_es_e;
      const double rho0 = (r_s - r_a).norm();
      const double closed = wgs84::omega_ie / kC * (r_s.x() * r_a.y() - r_s.y() * r_a.x());  // Groves (8.36)
      const double sagnac = geometric_range(r_s, r_a).range - rho0;
      // Second-order terms: the satellite's displacement theta |r_s| across the
      // line of sight ((theta |r_s|)^2 / rho0), the cosine term theta^2 |r_s|,
      // and theta evaluated at rho instead of rho0 (closed^2 / rho0).
      const double theta = wgs84::omega_ie * rho0 / kC;
      const double bound = std::pow(theta * r_s.norm(), 2) / rho0 + theta * theta * r_s.norm() + 2 * closed * closed / rho0;
      EXPECT_LT(bound, 5e-3);
      EXPECT_NEAR(sagnac, closed, bound) << "satellite " << j;
      EXPECT_LT(std::abs(sagnac), 40.0);
    }
  }
}

TEST(Ranging, JacobiansMatchCentralDifferences) {
  for (const Geodetic& g : {kLondon, kQuito}) {
    const Scene s = make_scene(g);
    for (int j = 0; j < s.sats.count; ++j) {
      const SatelliteState& sat = s.sats.sat[static_cast<std::size_t>(j)];
      // x = (r_ea_e, v_ea_e, offset, drift) -> (pseudo-range, pseudo-range rate)
      Eigen::Matrix<double, 8, 1> x0;
      x0 << s.r_ea_e, s.v_ea_e, kOffset, kDrift;
      auto f = [&](const Eigen::Matrix<double, 8, 1>& x) {
        const RangingPrediction p = predict_ranging(sat, x.head<3>(), x.segment<3>(3), x(6), x(7));
        return Eigen::Vector2d(p.pseudorange, p.pseudo_range_rate);
      };
      Eigen::Matrix<double, 8, 1> h;
      h << Vector3d::Constant(10.0), Vector3d::Constant(1.0), 1.0, 1.0;
      const Eigen::Matrix<double, 2, 8> J = test::numerical_jacobian<2, 8>(f, x0, h);
      const RangingPrediction p = predict_ranging(sat, s.r_ea_e, s.v_ea_e, kOffset, kDrift);
      // pseudo-range rows: rounding eps |rho| / h ~ 5e-10; the 1/(1-k) factor differs from 1 by ~1e-6
      EXPECT_LT((p.d_rho_d_r - J.block<1, 3>(0, 0)).norm(), 1e-8) << "satellite " << j;
      EXPECT_LT((J.block<1, 3>(0, 3).norm()), 1e-9);
      EXPECT_NEAR(J(0, 6), RangingPrediction::d_rho_d_clock, 1e-8);
      EXPECT_NEAR(J(0, 7), 0.0, 1e-8);
      // the documented first-order form -u^T within |k| < 3e-6
      EXPECT_LT((p.d_rho_d_r + p.u_as_e.transpose()).norm(), 3e-6);
      // range-rate rows: |d/dr| ~ 3e-4 1/s; rounding ~1e-12 |w| / h; Sagnac terms ~1e-9 are resolved
      EXPECT_LT((p.d_rate_d_r - J.block<1, 3>(1, 0)).norm(), 1e-11) << "satellite " << j;
      EXPECT_LT((p.d_rate_d_v - J.block<1, 3>(1, 3)).norm(), 1e-9);
      EXPECT_NEAR(J(1, 6), 0.0, 1e-9);
      EXPECT_NEAR(J(1, 7), RangingPrediction::d_rate_d_drift, 1e-9);
      EXPECT_GT(p.d_rate_d_r.norm(), 1e-5);  // not negligible: the line of sight turns
    }
  }
}

TEST(Ranging, RangeRateIsTheTimeDerivativeOfTheRange) {
  // Straight motion in ECEF over +-h: d/dt |C(w rho/c) r_s(t) - r_a(t)| = u^T (C v_s - v_a) / (1 - k),
  // while (8.44) = u^T (C v_s - v_a) (the Omega_ie terms cancel: C commutes with
  // Omega_ie and Omega_ie u is orthogonal to u). So rho_dot = (1 - k) d rho / dt.
  const Scene s = make_scene(kQuito);
  for (int j = 0; j < s.sats.count; ++j) {
    const SatelliteState& sat = s.sats.sat[static_cast<std::size_t>(j)];
    const double h = 0.01;  // [s]
    auto range_at = [&](double t) {
      return geometric_range(sat.r_es_e + t * sat.v_es_e, s.r_ea_e + t * s.v_ea_e).range;
    };
    const double numeric = (range_at(h) - range_at(-h)) / (2 * h);
    const GeometricRange gr = geometric_range(sat.r_es_e, s.r_ea_e);
    // rounding 4e-9 m / 0.02 s; truncation h^2/6 * 1e-4 m/s^3
    EXPECT_NEAR(range_rate(sat, s.r_ea_e, s.v_ea_e), (1.0 - gr.sagnac_slope) * numeric, 1e-6) << "satellite " << j;
    EXPECT_LT(std::abs(gr.sagnac_slope), 3e-6);
  }
}

// ---------------------------------------------------------------- least squares

RangingVariances constant_variances(double var_rho, double var_rate) {
  RangingVariances v;
  v.pseudorange.fill(var_rho);
  v.pseudo_range_rate.fill(var_rate);
  return v;
}

TEST(LeastSquares, ExactRangesFromTheEarthsCentre) {
  for (const Geodetic& g : {kLondon, kQuito}) {
    const Scene s = make_scene(g);
    const LeastSquaresFix fix = least_squares_fix(s.sats, exact_measurements(s), constant_variances(1.0, 1e-4));
    ASSERT_TRUE(fix.converged);
    EXPECT_EQ(fix.satellites, s.sats.count);
    EXPECT_GT(fix.iterations, 2);
    EXPECT_LE(fix.iterations, LeastSquaresOptions{}.max_iterations);
    EXPECT_LT((fix.r_ea_e - s.r_ea_e).norm(), 1e-3);
    EXPECT_NEAR(fix.clock_offset, kOffset, 1e-3);
    EXPECT_LT((fix.v_ea_e - s.v_ea_e).norm(), 1e-6);
    EXPECT_NEAR(fix.clock_drift, kDrift, 1e-6);
  }
}

TEST(LeastSquares, FromAPreviousFixConvergesFaster) {
  const Scene s = make_scene(kLondon);
  const RangingMeasurements z = exact_measurements(s);
  const LeastSquaresFix cold = least_squares_fix(s.sats, z, constant_variances(1.0, 1e-4));
  LeastSquaresGuess guess;
  guess.r_ea_e = s.r_ea_e + Vector3d(30.0, -20.0, 10.0);
  guess.v_ea_e = s.v_ea_e + Vector3d(1.0, 1.0, -1.0);
  guess.clock_offset = kOffset - 50.0;
  guess.clock_drift = kDrift + 2.0;
  const LeastSquaresFix warm = least_squares_fix(s.sats, z, constant_variances(1.0, 1e-4), guess);
  ASSERT_TRUE(warm.converged);
  EXPECT_LT(warm.iterations, cold.iterations);
  EXPECT_LT((warm.r_ea_e - s.r_ea_e).norm(), 1e-3);
  EXPECT_LT((warm.v_ea_e - s.v_ea_e).norm(), 1e-6);
}

TEST(LeastSquares, FewerThanFourSatellitesGiveNoFix) {
  const Scene s = make_scene(kLondon, 3);
  const LeastSquaresFix fix = least_squares_fix(s.sats, exact_measurements(s), constant_variances(1.0, 1e-4));
  EXPECT_FALSE(fix.converged);
  EXPECT_EQ(fix.satellites, 3);
  EXPECT_EQ(fix.iterations, 0);
  const Scene four = make_scene(kLondon, 4);
  EXPECT_TRUE(least_squares_fix(four.sats, exact_measurements(four), constant_variances(1.0, 1e-4)).converged);
}

TEST(LeastSquares, CountsMustAgree) {
  const Scene s = make_scene(kLondon);
  RangingMeasurements z = exact_measurements(s);
  z.count = 5;
  EXPECT_THROW(least_squares_fix(s.sats, z, constant_variances(1.0, 1e-4)), std::invalid_argument);
}

// Per-satellite sigmas, so that the weights matter.
constexpr std::array<double, 8> kSigmaRho{0.5, 1.0, 2.0, 3.0, 0.8, 1.5, 2.5, 0.7};     // [m]
constexpr std::array<double, 8> kSigmaRate{0.01, 0.02, 0.05, 0.03, 0.02, 0.04, 0.06, 0.015};  // [m/s]

// Chi-square checks of N error vectors against P: each diagonal and the mean NEES.
void expect_covariance(const std::vector<Vector4d>& e, const Matrix4d& P) {
  const int N = static_cast<int>(e.size());
  const Eigen::LLT<Matrix4d> llt(P);
  const analysis::Interval per_axis = analysis::chi2_interval(N, 0.999);
  for (int i = 0; i < 4; ++i) {
    double s = 0.0;
    for (const Vector4d& v : e) s += v(i) * v(i) / P(i, i);
    EXPECT_TRUE(per_axis.contains(s)) << "component " << i << ": sum e^2/P = " << s << " outside [" << per_axis.lower
                                      << ", " << per_axis.upper << "]";
  }
  double nees = 0.0;
  for (const Vector4d& v : e) nees += v.dot(llt.solve(v));
  const analysis::Interval b = analysis::anees_interval(N, 4, 0.999);
  EXPECT_TRUE(b.contains(nees / N)) << "mean NEES " << nees / N << " outside [" << b.lower << ", " << b.upper << "]";
}

TEST(LeastSquares, MonteCarloPositionClockCovarianceIsHtWHInverse) {
  const Scene s = make_scene(kLondon);
  const RangingMeasurements exact = exact_measurements(s);
  RangingVariances var = constant_variances(1.0, 1e-4);
  for (std::size_t j = 0; j < kSigmaRho.size(); ++j) var.pseudorange[j] = kSigmaRho[j] * kSigmaRho[j];
  const Matrix4d P = independent_covariance(s, var.pseudorange);
  sim::Rng rng(kSeed, 0, sim::stream::user);
  constexpr int N = 2000;
  std::vector<Vector4d> err;
  err.reserve(N);
  for (int k = 0; k < N; ++k) {
    RangingMeasurements z = exact;
    for (int j = 0; j < z.count; ++j) z.pseudorange[static_cast<std::size_t>(j)] += kSigmaRho[static_cast<std::size_t>(j)] * rng.normal();
    const LeastSquaresFix fix = least_squares_fix(s.sats, z, var);
    ASSERT_TRUE(fix.converged);
    Vector4d e;
    e << fix.r_ea_e - s.r_ea_e, fix.clock_offset - kOffset;
    err.push_back(e);
    if (k == 0) {
      EXPECT_LT(test::relative_difference(fix.P_position_clock, P), 1e-4);  // the reported P
    }
  }
  expect_covariance(err, P);
}

TEST(LeastSquares, MonteCarloVelocityDriftCovarianceIsHtWHInverse) {
  const Scene s = make_scene(kQuito);
  const RangingMeasurements exact = exact_measurements(s);
  RangingVariances var = constant_variances(1.0, 1.0);
  for (std::size_t j = 0; j < kSigmaRate.size(); ++j) var.pseudo_range_rate[j] = kSigmaRate[j] * kSigmaRate[j];
  const Matrix4d P = independent_covariance(s, var.pseudo_range_rate);
  sim::Rng rng(kSeed, 1, sim::stream::user);
  constexpr int N = 2000;
  std::vector<Vector4d> err;
  err.reserve(N);
  for (int k = 0; k < N; ++k) {
    RangingMeasurements z = exact;
    for (int j = 0; j < z.count; ++j)
      z.pseudo_range_rate[static_cast<std::size_t>(j)] += kSigmaRate[static_cast<std::size_t>(j)] * rng.normal();
    const LeastSquaresFix fix = least_squares_fix(s.sats, z, var);
    ASSERT_TRUE(fix.converged);
    Vector4d e;
    e << fix.v_ea_e - s.v_ea_e, fix.clock_drift - kDrift;
    err.push_back(e);
    if (k == 0) {
      EXPECT_LT(test::relative_difference(fix.P_velocity_drift, P), 1e-4);
    }
  }
  expect_covariance(err, P);
}

TEST(LeastSquares, SensitivityIsTheSolversResponseToEachMeasurement) {
  // Each satellite's pseudo-range (range rate) moved by +-d: the converged
  // fix moves by the column of the sensitivity (central difference through
  // the nonlinear solver), and a common error moves the clock alone.
  const Scene s = make_scene(kLondon);
  RangingVariances var = constant_variances(1.0, 1e-4);
  for (std::size_t j = 0; j < kSigmaRho.size(); ++j) {
    var.pseudorange[j] = kSigmaRho[j] * kSigmaRho[j];
    var.pseudo_range_rate[j] = kSigmaRate[j] * kSigmaRate[j];
  }
  const LeastSquaresSensitivity g = least_squares_sensitivity(s.sats, s.r_ea_e, s.v_ea_e, var);
  ASSERT_TRUE(g.valid);
  EXPECT_LT(test::relative_difference(g.P_position_clock, independent_covariance(s, var.pseudorange)), 1e-4);
  EXPECT_LT(test::relative_difference(g.P_velocity_drift, independent_covariance(s, var.pseudo_range_rate)), 1e-4);
  LeastSquaresOptions tight;
  tight.tolerance = 1e-6;  // [m] (|r| ~ 6.4e6 m: near the rounding of the position)
  auto solve = [&](const RangingMeasurements& z) {
    const LeastSquaresFix f = least_squares_fix(s.sats, z, var, {}, tight);
    EXPECT_TRUE(f.converged);
    Eigen::Matrix<double, 8, 1> x;
    x << f.r_ea_e, f.clock_offset, f.v_ea_e, f.clock_drift;
    return x;
  };
  const RangingMeasurements exact = exact_measurements(s);
  constexpr double d_rho = 10.0, d_rate = 0.5;  // [m], [m/s]
  for (int j = 0; j < s.sats.count; ++j) {
    const auto u = static_cast<std::size_t>(j);
    RangingMeasurements up = exact, down = exact;
    up.pseudorange[u] += d_rho;
    down.pseudorange[u] -= d_rho;
    const Eigen::Matrix<double, 8, 1> dr = (solve(up) - solve(down)) / (2.0 * d_rho);
    EXPECT_LT((dr.head<4>() - g.position_clock.col(j)).norm(), 1e-5) << "pseudo-range of satellite " << j;
    // ... and the velocity, solved at the moved position
    const Eigen::Vector4d dv_dr = g.velocity_drift_per_position * g.position_clock.col(j).head<3>();
    EXPECT_LT((dr.tail<4>() - dv_dr).norm(), 1e-8 + 1e-3 * dv_dr.norm()) << "velocity from the pseudo-range of satellite " << j;
    EXPECT_GT(dv_dr.head<3>().norm(), 1e-5);  // [m/s per m]: the term is there
    up = exact;
    down = exact;
    up.pseudo_range_rate[u] += d_rate;
    down.pseudo_range_rate[u] -= d_rate;
    const Eigen::Matrix<double, 8, 1> dv = (solve(up) - solve(down)) / (2.0 * d_rate);
    EXPECT_LT((dv.tail<4>() - g.velocity_drift.col(j)).norm(), 1e-5) << "range rate of satellite " << j;
  }
  const Eigen::Vector4d common = g.position_clock.leftCols(s.sats.count).rowwise().sum();
  EXPECT_LT((common - Eigen::Vector4d(0, 0, 0, 1)).norm(), 1e-9);
  EXPECT_TRUE(g.position_clock.rightCols(kMaxSatellites - s.sats.count).isZero(0.0));
  EXPECT_FALSE(least_squares_sensitivity(make_scene(kLondon, 3).sats, s.r_ea_e, s.v_ea_e, var).valid);
}

// ---------------------------------------------------------------- no allocation per epoch

TEST(LeastSquares, NoHeapAllocationPerEpoch) {
  const Scene s = make_scene(kLondon);
  const RangingVariances var = constant_variances(4.0, 4e-4);
  sim::RangingErrorSpec spec;
  spec.multipath = {0.5, 10.0};
  spec.clock.phase_psd = 0.1;
  spec.clock.frequency_psd = 0.01;
  sim::RangingReceiver rx(spec, sim::Rng(kSeed, 2, sim::stream::user));
  std::array<double, kMaxSatellites> el{};
  for (std::size_t j = 0; j < kSky.size(); ++j) el[j] = kSky[j].el * deg;
  RangingMeasurements z;
  rx.measure(0.0, s.r_ea_e, s.v_ea_e, s.sats, el, z);  // warm-up
  const long before = g_allocations.load();
  double sink = 0.0;
  for (int k = 1; k <= 20; ++k) {
    rx.measure(0.5 * k, s.r_ea_e, s.v_ea_e, s.sats, el, z);
    const LeastSquaresFix fix = least_squares_fix(s.sats, z, var);
    sink += fix.clock_offset;
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  {  // the counter sees allocations
    const long b = g_allocations.load();
    std::vector<double> v(8);
    sink += v[0];
    EXPECT_GT(g_allocations.load(), b);
  }
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace navmc::nav
