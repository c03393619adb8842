// Land-vehicle aiding in the Monte-Carlo engine (issue 20): ZUPT at rest
// against the closed forms of what it can and cannot observe; the outage of
// a straight drive with the non-holonomic constraint and the odometer
// against the errors they leave (heading x distance, scale factor x
// distance); a matched filter with every aid against the gate; thread
// invariance.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "analysis/metrics/chi_square.hpp"
#include "app/run.hpp"
#include "config/scenario.hpp"
#include "engine/trial.hpp"
#include "nav/core/constants.hpp"
#include "nav/core/earth.hpp"
#include "sim/trajectory/truth.hpp"

using namespace navmc;

namespace {

std::string data(const std::string& f) { return std::string(NAVMC_SOURCE_DIR) + "/tests/app/data/" + f; }

struct Loaded {
  app::Scenario s;
  sim::Truth truth;
};

Loaded load(const std::string& file, const std::vector<std::string>& set = {}) {
  Loaded x;
  x.s = app::load_scenario(data(file), set);
  x.truth = sim::generate_truth(x.s.trajectory, x.s.imu.rate_hz, x.s.duration);
  return x;
}

app::RunResult run(const Loaded& x, int threads = 0) {
  app::RunOptions opt;
  opt.quiet = true;
  if (threads > 0) opt.threads = threads;
  return app::run_monte_carlo(x.s, x.truth, opt);
}

int group(const analysis::EnsembleLayout& L, const char* name) {
  const int g = L.group_index(name);
  EXPECT_GE(g, 0) << name;
  return g;
}

}  // namespace

// ZUPT alone on a level body at rest: the velocity it observes is driven by
// g phi + b_a (a tilt phi and the horizontal accelerometer bias b_a give the
// same specific-force error), so only their sum is observable: with a prior
// phi ~ N(0, s_phi^2) and b_a ~ N(0, s_b^2), the tilt's posterior tends to
// 1 / sqrt(1 / s_phi^2 + g^2 / s_b^2), i.e. sigma_ba / g when the prior tilt
// is the larger. Measured at the end of 10 min on both horizontal axes.
TEST(LandVehicle, ZuptAtRestTiltSigmaTendsToAccelBiasOverG) {
  const Loaded x = load("static_zupt.yaml");
  const app::RunResult r = run(x);
  const auto& st = *r.stats;
  const int att = group(st.layout(), "attitude_ned");
  const auto sigma = st.sigma(att);
  const double g = nav::gravity_ecef(x.truth.r_eb_e[0]).norm();
  const double s_phi = 0.5 * M_PI / 180.0, s_b = 1e-3 * 9.80665;
  const double expected = 1.0 / std::sqrt(1.0 / (s_phi * s_phi) + g * g / (s_b * s_b));
  const Eigen::Index K = sigma.rows();
  for (int axis = 0; axis < 2; ++axis)
    EXPECT_NEAR(sigma(K - 1, axis), expected, 0.02 * expected) << "axis " << axis;
  EXPECT_GT(r.summary.events.size(), 0u);
  EXPECT_EQ(r.summary.events[2].first, "zero_velocity");
  EXPECT_EQ(r.summary.events[2].second, static_cast<std::int64_t>(600 * 10) * st.trials());  // every 0.1 s
}

// ZUPT does not make heading observable: with a heading prior of 0.5 deg,
// below the gyrocompassing limit sigma_bg,E / (w_ie cos L) (5.4 deg for
// 1 deg/h), the heading sigma grows as sqrt(s0^2 + (sigma_bg,D t)^2 + N^2 t)
// (vertical gyro bias and ARW). Asserted: never above that growth (which
// has no information at all) and within 3% below it (the gyrocompassing
// information, ~(s0 w_N / sigma_bg,E)^2 ~ 1% of the variance, and its
// growth with t). With a prior above the limit the filter's heading sigma
// falls below it while the Monte-Carlo RMS does not: docs/LAND_VEHICLE.md,
// seen and left alone.
TEST(LandVehicle, ZuptAtRestLeavesHeadingUnobservable) {
  const double d2r = M_PI / 180.0;
  const double s_bg = 1.0 * d2r / 3600.0, arw = 0.05 * d2r / 60.0;
  const double limit = s_bg / (nav::wgs84::omega_ie * std::cos(45.0 * d2r));
  const Loaded x = load("static_zupt.yaml");
  const app::RunResult r = run(x);
  const auto& st = *r.stats;
  const auto sigma = st.sigma(group(st.layout(), "attitude_ned"));
  const double s0 = 0.5 * d2r;
  for (Eigen::Index k = 0; k < sigma.rows(); k += 30) {
    const double t = st.layout().time[static_cast<std::size_t>(k)];
    const double no_information = std::sqrt(s0 * s0 + s_bg * s_bg * t * t + arw * arw * t);
    EXPECT_LE(sigma(k, 2), no_information * (1.0 + 1e-6)) << "t = " << t;
    EXPECT_GE(sigma(k, 2), 0.97 * no_information) << "t = " << t;
  }
  EXPECT_LT(sigma(sigma.rows() - 1, 2), limit);  // the prior, not a gyrocompass, rules
  EXPECT_GT(sigma(sigma.rows() - 1, 2), 1.03 * s0);  // and it grew
}

// A straight drive north with a 60 s outage, trial by trial from the
// per-trial records. With the NHC the velocity stays along the estimated
// heading: the east (cross-track) velocity error is v psi_D (psi_D the
// heading error, estimated minus true: the estimated forward axis is
// N + psi_D E), so the cross-track error grows as the heading error times
// the distance. With the odometer the speed is the measured one over
// (1 + s^): its error is -(s^ - s) v, and the along-track error grows as the
// scale-factor error times the distance. Asserted at every outage epoch,
// over the 200 trials: the RMS of (actual - predicted) velocity error below
// 15% of the RMS of the actual one, and the least-squares slope of actual on
// predicted within 10% of 1. (The position errors themselves also move at
// each NHC and odometer update, through the filter's correlations, so their
// growth is not the plain integral of these velocities.)
TEST(LandVehicle, StraightOutageErrorsFollowHeadingAndScaleFactorTimesDistance) {
  const Loaded x = load("straight_car.yaml");
  engine::TrialContext ctx(x.s, x.truth);
  const auto& L = ctx.layout;
  const int vel = group(L, "velocity_ned"), att = group(L, "attitude_ned"), odo = group(L, "odometer_scale_factor");
  const int k0 = 31, k1 = 90;  // outage [30 s, 90 s): epochs at 1 Hz after its first update-free second
  std::vector<double> cross, cross_pred, along, along_pred;
  analysis::TrialRecord rec(L);
  for (int trial = 0; trial < 200; ++trial) {
    engine::run_trial(ctx, trial, rec);
    ASSERT_EQ(rec.status, analysis::TrialStatus::ok);
    for (int k = k0; k < k1; ++k) {
      const auto step = static_cast<std::size_t>(std::llround(k * x.s.imu.rate_hz));
      const double v = x.truth.v_eb_e[step].norm();
      cross.push_back(rec.error[vel](k, 1));
      cross_pred.push_back(v * rec.error[att](k, 2));
      along.push_back(rec.error[vel](k, 0));
      along_pred.push_back(-v * rec.error[odo](k, 0));
    }
  }
  auto check = [](const std::vector<double>& y, const std::vector<double>& p, const char* what) {
    double yp = 0.0, pp = 0.0, yy = 0.0, rr = 0.0;
    for (std::size_t i = 0; i < y.size(); ++i) {
      yp += y[i] * p[i];
      pp += p[i] * p[i];
      yy += y[i] * y[i];
      rr += (y[i] - p[i]) * (y[i] - p[i]);
    }
    const double slope = yp / pp;
    EXPECT_NEAR(slope, 1.0, 0.1) << what;
    EXPECT_LT(std::sqrt(rr / yy), 0.15) << what << ": residual share";
    std::printf("%s: slope %.3f, residual %.3f of the RMS %.4f m/s\n", what, slope, std::sqrt(rr / yy),
                std::sqrt(yy / static_cast<double>(y.size())));
  };
  check(cross, cross_pred, "cross-track velocity vs v x heading error");
  check(along, along_pred, "along-track velocity vs -v x scale-factor error");
}

// A matched filter with every aid (odometer, NHC, ZUPT, ZARU; mounting
// pitch and yaw estimated) passes the gate of Engine.MatchedFilterIsConsistent:
// ANEES of position, velocity, attitude and the full state (which includes
// the 3 vehicle states) inside the 95% interval at >= 85% of epochs, the
// mean GNSS NIS inside its 99.9% interval; and its statistics are bitwise
// the same on 1 and 2 threads.
TEST(LandVehicle, MatchedFilterWithEveryAidPassesTheGate) {
  const Loaded x = load("aided_car.yaml");
  const app::RunResult r = run(x);
  const auto& st = *r.stats;
  const auto& L = st.layout();
  EXPECT_EQ(static_cast<int>(L.events.size()), 4);
  for (const char* b : {"nees_position", "nees_velocity", "nees_attitude", "nees"})
    EXPECT_GE(st.nees_inside_share(L.nees_index(b)), 0.85) << b;
  const double m = st.overall_mean_nis();
  const auto all = st.nis_count().sum();
  const auto bounds = analysis::chi2_interval(static_cast<double>(all) * L.nis_dof, 0.999);
  EXPECT_GT(m, bounds.lower / static_cast<double>(all));
  EXPECT_LT(m, bounds.upper / static_cast<double>(all));
  for (const auto& [name, total] : r.summary.events) EXPECT_GT(total, 0) << name;
  EXPECT_EQ(r.summary.diverged_trials, 0);
  // Each aid's own NIS: summed over all its updates and trials it is
  // chi-square with the summed dimensions as dof; its mean per dof inside the
  // 99.9% interval (a factor 2 in a noise belief moves it by 4x or 1/4, far
  // outside: the dof run to 1e5 and more). The odometer is the exception, and
  // the test says so: its 1 mm quantization with the remainder carried has the
  // variance q^2 / (6 T^2) the filter assumes while the car moves, but at rest
  // (60 s of this run) the truncated pulse count of a noisy speed around 0 has
  // 30% less (2.9e-4 against 4.17e-4 (m/s)^2; 2e5 outputs of Odometer::measure
  // re-implemented in Python: 4.16e-4 at 15 m/s and 3.3 m/s, 2.9e-4 at 0, lag-1
  // correlation +0.14), so the odometer's NIS per dof falls below its interval
  // (measured 0.915 in [0.996, 1.004]); with quantization 0, and nothing else
  // changed, it is inside (0.999): asserted below.
  const auto nis_per_dof = [](const analysis::EnsembleAccumulator& acc, std::size_t e) {
    const std::int64_t dof = acc.event_nis_dof()(static_cast<Eigen::Index>(e));
    EXPECT_GT(dof, 0) << acc.layout().events[e];
    const auto c = analysis::chi2_interval(static_cast<double>(dof), 0.999);
    struct R {
      double value, lower, upper;
    };
    return R{acc.event_nis()(static_cast<Eigen::Index>(e)) / static_cast<double>(dof), c.lower / static_cast<double>(dof),
             c.upper / static_cast<double>(dof)};
  };
  for (std::size_t e = 0; e < L.events.size(); ++e) {
    const auto n = nis_per_dof(st, e);
    if (L.events[e] == "odometer") {
      EXPECT_LT(n.value, n.lower) << "odometer: the at-rest quantization mismatch is gone; update docs/LAND_VEHICLE.md";
    } else {
      EXPECT_GT(n.value, n.lower) << L.events[e];
      EXPECT_LT(n.value, n.upper) << L.events[e];
    }
  }
  {
    const app::RunResult q0 = run(load("aided_car.yaml", {"vehicle.odometer.quantization=0 m", "trials=40"}));
    const auto& L0 = q0.stats->layout();
    for (std::size_t e = 0; e < L0.events.size(); ++e) {
      const auto n = nis_per_dof(*q0.stats, e);
      EXPECT_GT(n.value, n.lower) << L0.events[e] << " without quantization";
      EXPECT_LT(n.value, n.upper) << L0.events[e] << " without quantization";
    }
  }

  Loaded small = load("aided_car.yaml", {"trials=6", "duration=120 s", "gnss.outages[0].start=60 s",
                                         "gnss.outages[0].duration=20 s"});
  const app::RunResult a = run(small, 1), b = run(small, 2);
  for (int g = 0; g < static_cast<int>(a.stats->layout().groups.size()); ++g) {
    EXPECT_EQ(a.stats->rms(g), b.stats->rms(g));
    EXPECT_EQ(a.stats->sigma(g), b.stats->sigma(g));
  }
  EXPECT_EQ(a.stats->events(), b.stats->events());
}
