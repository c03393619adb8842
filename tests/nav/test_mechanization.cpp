// ECEF strapdown mechanization against closed-form motions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "nav/core/constants.hpp"
#include "nav/core/earth.hpp"
#include "nav/core/rotation.hpp"
#include "nav/ins/mechanization.hpp"

using namespace navmc::nav;

// A body at rest at 45 N 7 E, 300 m, slightly tilted.
static NavState at_rest() {
  NavState s;
  s.r_eb_e = geodetic_to_ecef({45 * units::deg, 7 * units::deg, 300.0});
  s.C_b_e = C_e_n(45 * units::deg, 7 * units::deg).transpose() * euler_to_dcm(Vector3d(0.02, -0.01, 0.7));
  return s;
}

TEST(Mechanization, StationaryBodyStaysPutForAnHour) {
  // At rest in ECEF, the body senses f_ib_b = -C_e_b g_b_e and w_ib_b = C_e_b w_ie_e.
  const double dt = 0.01;
  const std::int64_t n = std::llround(3600.0 / dt);
  NavState s = at_rest();
  const NavState s0 = s;
  ImuIncrement inc;
  inc.dtheta_ib_b = s0.C_b_e.transpose() * omega_ie_e() * dt;
  inc.dv_ib_b = -s0.C_b_e.transpose() * gravity_ecef(s0.r_eb_e) * dt;
  for (std::int64_t k = 0; k < n; ++k) s = mechanize(s, inc, dt);
  EXPECT_LT((s.r_eb_e - s0.r_eb_e).norm(), 1e-3);
  EXPECT_LT(log_so3(s.C_b_e * s0.C_b_e.transpose()).norm(), 1e-9);
  EXPECT_LT(s.v_eb_e.norm(), 1e-5);
}

// The filter orthonormalizes the DCM only every kOrthonormalizeInterval steps
// (nav/filter/ins_gnss_filter.hpp). Over an hour at rest, turning at 0.5 rad/s
// about a body axis (attitude rounding accumulates at every step), the
// orthonormality error stays at the rounding level and the navigation
// solution stays put as tightly as with the correction at every step; without
// any correction the error grows by orders of magnitude.
TEST(Mechanization, OrthonormalizingEvery16StepsKeepsTheDcmOrthonormal) {
  const double dt = 0.01;
  const std::int64_t n = std::llround(3600.0 / dt);
  const NavState s0 = at_rest();
  auto run = [&](int interval, double& worst) {
    NavState s = s0;
    worst = 0.0;
    const Vector3d w_ib_b(0.0, 0.0, 0.5);  // [rad/s] about the body z axis
    for (std::int64_t k = 0; k < n; ++k) {
      ImuIncrement inc;
      // f and w of a body at rest turning about its z axis (the specific force
      // resolved in body axes turns with it); the Earth rate enters w.
      const Matrix3d C_b_e = s0.C_b_e * exp_so3(w_ib_b * (static_cast<double>(k) + 0.5) * dt);
      inc.dtheta_ib_b = w_ib_b * dt + C_b_e.transpose() * omega_ie_e() * dt;
      inc.dv_ib_b = -C_b_e.transpose() * gravity_ecef(s0.r_eb_e) * dt;
      s = mechanize(s, inc, dt, interval > 0 && (k + 1) % interval == 0);
      if (k % 1000 == 0) worst = std::max(worst, (s.C_b_e * s.C_b_e.transpose() - Matrix3d::Identity()).cwiseAbs().maxCoeff());
    }
    return s;
  };
  double worst16 = 0.0, worst_never = 0.0, worst1 = 0.0;
  const NavState every = run(1, worst1);
  const NavState s16 = run(16, worst16);
  run(0, worst_never);
  std::printf("max |C C^T - I|: every step %.2e, every 16 steps %.2e, never %.2e\n", worst1, worst16, worst_never);
  // Measured: 5.6e-16 every step, 2.7e-15 every 16 steps (16 steps of
  // rounding, ~1.7e-16 each), 3.3e-11 never (the bias grows linearly).
  EXPECT_LT(worst16, 5e-15);
  EXPECT_GT(worst_never, 10.0 * worst16);
  EXPECT_LT((s16.r_eb_e - every.r_eb_e).norm(), 1e-3);
  EXPECT_LT((s16.v_eb_e - every.v_eb_e).norm(), 1e-6);
}

TEST(Mechanization, ConstantRateRotationIsExactForAnyStep) {
  // C_b_e(t) = C_{e0}^{e(t)} C_b_e(0) exp(w_ib_b t): the precise attitude update
  // composes exactly, whatever the step.
  const Vector3d w_ib_b = Vector3d(0.3, -1.1, 0.6);  // [rad/s]
  const double T = 20.0;
  NavState s0;
  s0.r_eb_e = geodetic_to_ecef({-20 * units::deg, 100 * units::deg, 0.0});
  s0.C_b_e = euler_to_dcm(Vector3d(1.0, 0.2, -2.0));
  const Matrix3d expected = earth_rotation(T) * s0.C_b_e * exp_so3(w_ib_b * T);
  for (double dt : {0.0005, 0.01, 0.1, 1.0, 4.0}) {
    const std::int64_t n = std::llround(T / dt);
    NavState s = s0;
    ImuIncrement inc;
    inc.dtheta_ib_b = w_ib_b * dt;
    for (std::int64_t k = 0; k < n; ++k) s = mechanize(s, inc, dt);
    EXPECT_LT(log_so3(s.C_b_e * expected.transpose()).norm(), 1e-12) << dt;
  }
}

TEST(Mechanization, BackwardStepUndoesForwardStepAtRest) {
  // Integrating the stationary increments with -dt returns the attitude exactly.
  NavState s;
  s.r_eb_e = geodetic_to_ecef({10 * units::deg, 0, 0});
  s.C_b_e = euler_to_dcm(Vector3d(0.1, 0.2, 0.3));
  const double dt = 0.5;
  ImuIncrement inc;
  inc.dtheta_ib_b = Vector3d(0.01, 0.02, -0.03);
  const NavState f = mechanize(s, inc, dt);
  ImuIncrement back;
  back.dtheta_ib_b = -inc.dtheta_ib_b;
  const NavState b = mechanize(f, back, -dt);
  EXPECT_LT(log_so3(b.C_b_e * s.C_b_e.transpose()).norm(), 1e-15);
}
