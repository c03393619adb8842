// GNSS ranging error model (sim/gnss/ranging_errors.hpp) on hand-built
// geometries. Each term is switched on alone and its realizations, measured
// minus the error-free prediction, are checked against statistics derived
// here: white noise variances (chi-square), the elevation mapping against the
// thin-shell obliquity geometry, the clock's covariance after T against the
// closed form of the integrated two-state model, the multipath
// autocorrelation exp(-dt/T) (Fisher z), the receiver's believed variance
// against the realized single-epoch error, and stream separation between
// terms. Bounds are 99.9% two-sided; seeds are fixed and never tuned.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "analysis/metrics/chi_square.hpp"
#include "nav/core/constants.hpp"
#include "nav/core/earth.hpp"
#include "nav/gnss/least_squares.hpp"
#include "nav/gnss/ranging.hpp"
#include "sim/gnss/ranging_errors.hpp"
#include "sim/random/rng.hpp"

namespace navmc::sim {
namespace {

using Eigen::Vector3d;
using nav::units::deg;

constexpr double kOrbitRadius = 26561750.0;  // [m]
constexpr std::uint64_t kSeed = 190520;
constexpr double kZ999 = 3.2905;  // two-sided 99.9% normal quantile

struct Sky {
  Vector3d r_ea_e, v_ea_e;
  nav::SatelliteSet sats;
  std::array<double, nav::kMaxSatellites> el{};
};

// Satellites at the given (azimuth, elevation) [deg] on the sphere of radius
// kOrbitRadius (rho = -r.u + sqrt((r.u)^2 - |r|^2 + R^2)), ids first_id, ...
Sky make_sky(const std::vector<std::array<double, 2>>& az_el, int first_id = 1) {
  Sky s;
  const nav::Geodetic g{48.1 * deg, 11.6 * deg, 520.0};
  s.r_ea_e = nav::geodetic_to_ecef(g);
  const Eigen::Matrix3d C_n_e = nav::C_e_n(g.latitude, g.longitude).transpose();
  s.v_ea_e = C_n_e * Vector3d(20.0, 3.0, -0.2);
  s.sats.count = static_cast<int>(az_el.size());
  for (std::size_t j = 0; j < az_el.size(); ++j) {
    const double az = az_el[j][0] * deg, el = az_el[j][1] * deg;
    const Vector3d u = C_n_e * Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), -std::sin(el));
    const double ru = s.r_ea_e.dot(u);
    const double rho = -ru + std::sqrt(ru * ru - s.r_ea_e.squaredNorm() + kOrbitRadius * kOrbitRadius);
    s.sats.sat[j].id = first_id + static_cast<int>(j);
    s.sats.sat[j].r_es_e = s.r_ea_e + rho * u;
    s.sats.sat[j].v_es_e = Vector3d(-1500.0, 2500.0, 1000.0 * std::cos(az));
    s.el[j] = el;
  }
  return s;
}

const std::vector<std::array<double, 2>> kEight{{0, 80}, {45, 30}, {120, 45}, {200, 15}, {270, 60}, {320, 20}, {90, 10}, {160, 70}};

// Every term off, clock at zero.
RangingErrorSpec silent() {
  RangingErrorSpec s;
  s.sis_sigma = s.zenith_iono_sigma = s.zenith_tropo_sigma = 0.0;
  s.code_noise_sigma = s.range_rate_noise_sigma = 0.0;
  s.clock.offset = s.clock.drift = 0.0;
  return s;
}

// Measured minus error-free pseudo-range and rate of satellite j (clock 0).
struct Residual {
  double rho, rate;
};
Residual residual(const Sky& s, const nav::RangingMeasurements& z, int j) {
  const nav::RangingPrediction p = nav::predict_ranging(s.sats.sat[static_cast<std::size_t>(j)], s.r_ea_e, s.v_ea_e, 0.0, 0.0);
  return {z.pseudorange[static_cast<std::size_t>(j)] - p.pseudorange,
          z.pseudo_range_rate[static_cast<std::size_t>(j)] - p.pseudo_range_rate};
}

// sum x^2 / var over n zero-mean samples inside the chi-square(n) 99.9% interval.
void expect_variance(const std::vector<double>& x, double var, const char* what) {
  double s = 0.0;
  for (double v : x) s += v * v / var;
  const analysis::Interval b = analysis::chi2_interval(static_cast<double>(x.size()), 0.999);
  EXPECT_TRUE(b.contains(s)) << what << ": sum x^2/var = " << s << " outside [" << b.lower << ", " << b.upper << "]";
}

// Thin-shell obliquity (geometry, not Groves' formula): a ray at elevation el
// from the surface pierces a shell of height h at zenith angle z' with
// sin z' = R / (R + h) cos el; the slant factor is 1 / cos z'.
double thin_shell(double el, double h) {
  constexpr double R = 6371e3;
  const double s = R / (R + h) * std::cos(el);
  return 1.0 / std::sqrt(1.0 - s * s);
}

// ---------------------------------------------------------------- spec

TEST(RangingErrors, DefaultsAreGrovesDemoValues) {
  const RangingErrorSpec s;  // GNSS_Demo_1.m GNSS_config
  EXPECT_EQ(s.sis_sigma, 1.0);
  EXPECT_EQ(s.zenith_iono_sigma, 2.0);
  EXPECT_EQ(s.zenith_tropo_sigma, 0.2);
  EXPECT_EQ(s.code_noise_sigma, 1.0);
  EXPECT_EQ(s.range_rate_noise_sigma, 0.02);
  EXPECT_EQ(s.clock.offset, 10000.0);
  EXPECT_EQ(s.clock.drift, 100.0);
  EXPECT_EQ(s.multipath.sigma, 0.0);
  EXPECT_NO_THROW(check_ranging_error_spec(s));
}

TEST(RangingErrors, BadSpecsAndInputsThrow) {
  RangingErrorSpec s = silent();
  s.code_noise_sigma = -1.0;
  EXPECT_THROW(check_ranging_error_spec(s), std::invalid_argument);
  s = silent();
  s.multipath.sigma = 1.0;  // no correlation time
  EXPECT_THROW(RangingReceiver(s, Rng(kSeed, 0, stream::user)), std::invalid_argument);
  s = silent();
  s.clock.frequency_psd = std::nan("");
  EXPECT_THROW(check_ranging_error_spec(s), std::invalid_argument);

  RangingReceiver rx(silent(), Rng(kSeed, 0, stream::user));
  Sky sky = make_sky(kEight);
  nav::RangingMeasurements z;
  rx.measure(1.0, sky.r_ea_e, sky.v_ea_e, sky.sats, sky.el, z);
  EXPECT_THROW(rx.measure(0.5, sky.r_ea_e, sky.v_ea_e, sky.sats, sky.el, z), std::logic_error);
  sky.sats.sat[2].id = kMaxSatelliteId;
  EXPECT_THROW(rx.measure(2.0, sky.r_ea_e, sky.v_ea_e, sky.sats, sky.el, z), std::out_of_range);
  sky.sats.sat[2].id = sky.sats.sat[0].id;
  EXPECT_THROW(rx.measure(2.0, sky.r_ea_e, sky.v_ea_e, sky.sats, sky.el, z), std::invalid_argument);
}

// ---------------------------------------------------------------- white noise

TEST(RangingErrors, WhiteCodeAndRateNoiseVariances) {
  RangingErrorSpec spec = silent();
  spec.code_noise_sigma = 1.5;
  spec.range_rate_noise_sigma = 0.03;
  RangingReceiver rx(spec, Rng(kSeed, 0, stream::user));
  const Sky sky = make_sky(kEight);
  std::vector<double> code, rate;
  nav::RangingMeasurements z;
  for (int k = 0; k < 500; ++k) {  // 4000 samples
    rx.measure(0.5 * k, sky.r_ea_e, sky.v_ea_e, sky.sats, sky.el, z);
    ASSERT_EQ(z.count, sky.sats.count);
    for (int j = 0; j < z.count; ++j) {
      const Residual r = residual(sky, z, j);
      code.push_back(r.rho);
      rate.push_back(r.rate);
    }
  }
  expect_variance(code, 1.5 * 1.5, "code noise");
  expect_variance(rate, 0.03 * 0.03, "range-rate noise");
  double mean = 0.0;
  for (double v : code) mean += v / static_cast<double>(code.size());
  EXPECT_LT(std::abs(mean), kZ999 * 1.5 / std::sqrt(static_cast<double>(code.size())));
  // successive epochs uncorrelated (lag-1 correlation of one satellite, Fisher z)
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t i = 8; i < code.size(); i += 8) {
    sxy += code[i] * code[i - 8];
    sxx += code[i] * code[i];
  }
  EXPECT_LT(std::abs(std::atanh(sxy / sxx)), kZ999 / std::sqrt(500.0 - 3.0));
}

// ---------------------------------------------------------------- mapping functions

TEST(RangingErrors, MappingIsOneAtZenithAndFollowsTheThinShellObliquity) {
  EXPECT_NEAR(iono_mapping(90 * deg), 1.0, 1e-15);
  EXPECT_NEAR(tropo_mapping(90 * deg), 1.0, 1e-15);
  for (double el_deg : {0.0, 5.0, 10.0, 15.0, 30.0, 45.0, 60.0, 89.0}) {
    const double el = el_deg * deg;
    // ionosphere: shell at 350 km; troposphere: at 6.38 km (Groves' 0.899 and 0.998)
    EXPECT_NEAR(iono_mapping(el) / thin_shell(el, 350e3), 1.0, 3e-3) << el_deg;
    EXPECT_NEAR(tropo_mapping(el) / thin_shell(el, 6.38e3), 1.0, 1e-3) << el_deg;
  }
  // grows monotonically towards the horizon
  for (double el_deg = 1.0; el_deg <= 90.0; el_deg += 1.0) {
    EXPECT_GT(iono_mapping((el_deg - 1.0) * deg), iono_mapping(el_deg * deg));
    EXPECT_GT(tropo_mapping((el_deg - 1.0) * deg), tropo_mapping(el_deg * deg));
  }
  EXPECT_GT(iono_mapping(10 * deg), 2.5);
  EXPECT_GT(tropo_mapping(10 * deg), 5.0);
}

// Groves (9.79)/(9.80), written here from the book.
double groves_iono(double el) { return 1.0 / std::sqrt(1.0 - 0.899 * std::cos(el) * std::cos(el)); }
double groves_tropo(double el) { return 1.0 / std::sqrt(1.0 - 0.998 * std::cos(el) * std::cos(el)); }

TEST(RangingErrors, MappedIonoAndTropoSigmasAcrossTrials) {
  // One satellite per trial at zenith and at 12 deg: the error's variance is
  // (zenith sigma * m(el))^2, one draw per trial (a new pass each trial).
  for (double el_deg : {90.0, 12.0}) {
    for (int term = 0; term < 2; ++term) {
      RangingErrorSpec spec = silent();
      (term == 0 ? spec.zenith_iono_sigma : spec.zenith_tropo_sigma) = term == 0 ? 2.0 : 0.2;
      const double sigma = term == 0 ? 2.0 * groves_iono(el_deg * deg) : 0.2 * groves_tropo(el_deg * deg);
      const Sky sky = make_sky({{30.0, el_deg}});
      std::vector<double> x;
      nav::RangingMeasurements z;
      for (int trial = 0; trial < 2000; ++trial) {
        RangingReceiver rx(spec, Rng(kSeed, static_cast<std::uint64_t>(trial), stream::user));
        rx.measure(0.0, sky.r_ea_e, sky.v_ea_e, sky.sats, sky.el, z);
        x.push_back(residual(sky, z, 0).rho);
        EXPECT_EQ(residual(sky, z, 0).rate, 0.0);
      }
      expect_variance(x, sigma * sigma, term == 0 ? "iono" : "tropo");
    }
  }
}

TEST(RangingErrors, PassBiasIsKeptAndRemappedWhileVisibleAndRedrawnOnANewPass) {
  RangingErrorSpec spec = silent();
  spec.zenith_iono_sigma = 2.0;
  spec.sis_sigma = 0.0;
  RangingReceiver rx(spec, Rng(kSeed, 3, stream::user));
  Sky sky = make_sky({{30.0, 60.0}, {200.0, 40.0}});
  nav::RangingMeasurements z;
  rx.measure(0.0, sky.r_ea_e, sky.v_ea_e, sky.sats, sky.el, z);
  const double e0 = residual(sky, z, 0).rho;
  // same pass, lower elevation reported: the zenith draw is kept, mapped anew
  std::array<double, nav::kMaxSatellites> el = sky.el;
  el[0] = 20.0 * deg;
  rx.measure(1.0, sky.r_ea_e, sky.v_ea_e, sky.sats, el, z);
  const double e1 = residual(sky, z, 0).rho;
  EXPECT_NEAR(e1 / e0, groves_iono(20 * deg) / groves_iono(60 * deg), 1e-9);
  // satellite 1 leaves for one epoch, satellite 2 stays; then 1 returns: new draw for 1 only
  nav::SatelliteSet only2;
  only2.count = 1;
  only2.sat[0] = sky.sats.sat[1];
  std::array<double, nav::kMaxSatellites> el2{};
  el2[0] = sky.el[1];
  rx.measure(2.0, sky.r_ea_e, sky.v_ea_e, only2, el2, z);
  const double s2_before = residual(make_sky({{200.0, 40.0}}, 2), z, 0).rho;
  rx.measure(3.0, sky.r_ea_e, sky.v_ea_e, sky.sats, sky.el, z);
  EXPECT_NE(residual(sky, z, 0).rho, e0);  // a fresh N(0, 1) draw (equality has probability 0)
  EXPECT_NEAR(residual(sky, z, 1).rho, s2_before, 1e-8);
}

// ---------------------------------------------------------------- clock

TEST(RangingErrors, ClockCovarianceAfterTMatchesTheIntegratedModel) {
  RangingErrorSpec spec = silent();
  spec.clock = {10000.0, 0.5, 100.0, 0.1, 0.1, 0.5};  // offset, sigma, drift, sigma, S_cphi, S_cf
  // (the frequency noise dominates the offset variance, so a wrong dt^3 term would show)
  const double T = 10.0;
  const std::array<double, 5> times{0.3, 1.0, 2.7, 5.0, T};  // uneven gaps
  const Sky sky = make_sky({{30.0, 60.0}});
  // Mean: [b0 + d0 T, d0]. Covariance: Phi P0 Phi^T + Q(T), with the integral of
  // Phi(s) diag(S_cphi, S_cf) Phi(s)^T over [0, T]: Q = [[S_cphi T + S_cf T^3/3, S_cf T^2/2], [., S_cf T]].
  const double Sp = 0.1, Sf = 0.5;
  Eigen::Matrix2d Phi, P0, Q;
  Phi << 1.0, T, 0.0, 1.0;
  P0 << 0.25, 0.0, 0.0, 0.01;
  Q << Sp * T + Sf * T * T * T / 3.0, Sf * T * T / 2.0, Sf * T * T / 2.0, Sf * T;
  const Eigen::Matrix2d P = Phi * P0 * Phi.transpose() + Q;
  const Eigen::Vector2d mean(10000.0 + 100.0 * T, 100.0);
  const Eigen::Matrix2d Pinv = P.inverse();

  constexpr int N = 10000;
  std::vector<double> eb, ed;
  double nees = 0.0, sbd = 0.0, sbb = 0.0, sdd = 0.0;
  nav::RangingMeasurements z;
  for (int trial = 0; trial < N; ++trial) {
    RangingReceiver rx(spec, Rng(kSeed, static_cast<std::uint64_t>(trial), stream::user));
    for (double t : times) rx.measure(t, sky.r_ea_e, sky.v_ea_e, sky.sats, sky.el, z);
    const Residual r = residual(sky, z, 0);
    const Eigen::Vector2d e = Eigen::Vector2d(r.rho, r.rate) - mean;
    EXPECT_NEAR(r.rho, rx.clock_offset(), 1e-7);
    EXPECT_NEAR(r.rate, rx.clock_drift(), 1e-9);
    eb.push_back(e(0));
    ed.push_back(e(1));
    nees += e.dot(Pinv * e);
    sbd += e(0) * e(1);
    sbb += e(0) * e(0);
    sdd += e(1) * e(1);
  }
  expect_variance(eb, P(0, 0), "clock offset");
  expect_variance(ed, P(1, 1), "clock drift");
  const analysis::Interval b = analysis::anees_interval(N, 2, 0.999);
  EXPECT_TRUE(b.contains(nees / N)) << nees / N;
  const double r_sample = sbd / std::sqrt(sbb * sdd), r_model = P(0, 1) / std::sqrt(P(0, 0) * P(1, 1));
  EXPECT_LT(std::abs(std::atanh(r_sample) - std::atanh(r_model)), kZ999 / std::sqrt(N - 3.0));
}

TEST(RangingErrors, ClockProcessNoiseComposesOverIntervals) {
  // Q(t1 + t2) = Phi(t2) Q(t1) Phi(t2)^T + Q(t2): the discretization is exact.
  const ReceiverClockSpec c{0.0, 0.0, 0.0, 0.0, 0.7, 0.03};
  for (const auto& [t1, t2] : {std::array<double, 2>{0.5, 1.5}, {3.0, 0.01}, {10.0, 20.0}}) {
    Eigen::Matrix2d Phi;
    Phi << 1.0, t2, 0.0, 1.0;
    const Eigen::Matrix2d lhs = clock_process_noise(c, t1 + t2);
    const Eigen::Matrix2d rhs = Phi * clock_process_noise(c, t1) * Phi.transpose() + clock_process_noise(c, t2);
    EXPECT_LT((lhs - rhs).norm(), 1e-12 * lhs.norm());
  }
}

TEST(RangingErrors, DeterministicClockIsGrovesLinearDrift) {
  RangingErrorSpec spec = silent();
  spec.clock.offset = 10000.0;
  spec.clock.drift = 100.0;
  RangingReceiver rx(spec, Rng(kSeed, 0, stream::user));
  const Sky sky = make_sky(kEight);
  nav::RangingMeasurements z;
  for (double t : {0.0, 1.0, 7.5, 60.0}) {
    rx.measure(t, sky.r_ea_e, sky.v_ea_e, sky.sats, sky.el, z);
    for (int j = 0; j < z.count; ++j) {
      EXPECT_NEAR(residual(sky, z, j).rho, 10000.0 + 100.0 * t, 1e-7);
      EXPECT_NEAR(residual(sky, z, j).rate, 100.0, 1e-9);
    }
  }
}

// ---------------------------------------------------------------- multipath

TEST(RangingErrors, MultipathAutocorrelationIsExpMinusDtOverTau) {
  RangingErrorSpec spec = silent();
  spec.multipath = {2.0, 20.0};
  const Sky sky = make_sky({{30.0, 60.0}});
  constexpr int N = 4000;
  std::vector<double> m1, m2;
  nav::RangingMeasurements z;
  for (int trial = 0; trial < N; ++trial) {
    RangingReceiver rx(spec, Rng(kSeed, static_cast<std::uint64_t>(trial), stream::user));
    rx.measure(5.0, sky.r_ea_e, sky.v_ea_e, sky.sats, sky.el, z);
    m1.push_back(residual(sky, z, 0).rho);
    rx.measure(8.0, sky.r_ea_e, sky.v_ea_e, sky.sats, sky.el, z);  // an intermediate epoch
    rx.measure(15.0, sky.r_ea_e, sky.v_ea_e, sky.sats, sky.el, z);
    m2.push_back(residual(sky, z, 0).rho);
  }
  expect_variance(m1, 4.0, "multipath at first sight");
  expect_variance(m2, 4.0, "multipath later (stationary)");
  double s12 = 0.0, s11 = 0.0, s22 = 0.0;
  for (int i = 0; i < N; ++i) {
    s12 += m1[static_cast<std::size_t>(i)] * m2[static_cast<std::size_t>(i)];
    s11 += m1[static_cast<std::size_t>(i)] * m1[static_cast<std::size_t>(i)];
    s22 += m2[static_cast<std::size_t>(i)] * m2[static_cast<std::size_t>(i)];
  }
  const double r = s12 / std::sqrt(s11 * s22);
  EXPECT_LT(std::abs(std::atanh(r) - std::atanh(std::exp(-10.0 / 20.0))), kZ999 / std::sqrt(N - 3.0)) << r;
}

TEST(RangingErrors, SwitchingATermOnDoesNotShiftTheOthersDraws) {
  RangingErrorSpec code_only = silent();
  code_only.code_noise_sigma = 1.0;
  code_only.range_rate_noise_sigma = 0.02;
  RangingErrorSpec code_mp = code_only;
  code_mp.multipath = {1.5, 30.0};
  code_mp.sis_sigma = 1.0;
  RangingErrorSpec mp_only = silent();
  mp_only.multipath = code_mp.multipath;
  mp_only.sis_sigma = 1.0;
  const Rng stream_a(kSeed, 7, stream::gnss_noise);
  RangingReceiver a(code_only, stream_a), b(code_mp, stream_a), c(mp_only, stream_a);
  const Sky sky = make_sky(kEight);
  nav::RangingMeasurements za, zb, zc;
  for (int k = 0; k < 20; ++k) {
    const double t = 0.7 * k;
    a.measure(t, sky.r_ea_e, sky.v_ea_e, sky.sats, sky.el, za);
    b.measure(t, sky.r_ea_e, sky.v_ea_e, sky.sats, sky.el, zb);
    c.measure(t, sky.r_ea_e, sky.v_ea_e, sky.sats, sky.el, zc);
    for (int j = 0; j < za.count; ++j) {
      // b = a + (multipath + SIS), and c holds exactly that multipath + SIS
      EXPECT_NEAR(residual(sky, zb, j).rho - residual(sky, za, j).rho, residual(sky, zc, j).rho, 1e-7);
      EXPECT_EQ(zb.pseudo_range_rate[static_cast<std::size_t>(j)], za.pseudo_range_rate[static_cast<std::size_t>(j)]);
    }
  }
}

// ---------------------------------------------------------------- believed variance

TEST(RangingErrors, BelievedVarianceIsTheSumOfTheTerms) {
  RangingErrorSpec s;
  s.multipath = {0.7, 10.0};
  const double el = 25 * deg;
  const double expect = 1.0 + std::pow(2.0 * groves_iono(el), 2) + std::pow(0.2 * groves_tropo(el), 2) + 1.0 + 0.49;
  EXPECT_NEAR(pseudorange_variance(s, el), expect, 1e-12);
  EXPECT_NEAR(pseudorange_variance(s, 90 * deg), 1.0 + 4.0 + 0.04 + 1.0 + 0.49, 1e-12);
  EXPECT_NEAR(pseudo_range_rate_variance(s), 0.02 * 0.02, 1e-18);
}

TEST(RangingErrors, SingleEpochFixErrorMatchesTheBelievedCovariance) {
  // At one epoch every satellite's total error is an independent draw with the
  // believed variance, so the least-squares fix weighted with it has error
  // covariance (H^T W H)^-1: its mean NEES over trials is chi-square.
  RangingErrorSpec spec;  // Groves' defaults, clock 10 km / 100 m/s
  spec.multipath = {0.5, 15.0};
  const Sky sky = make_sky(kEight);
  nav::RangingVariances var;
  for (int j = 0; j < sky.sats.count; ++j) {
    var.pseudorange[static_cast<std::size_t>(j)] = pseudorange_variance(spec, sky.el[static_cast<std::size_t>(j)]);
    var.pseudo_range_rate[static_cast<std::size_t>(j)] = pseudo_range_rate_variance(spec);
  }
  constexpr int N = 1000;
  double nees_r = 0.0, nees_v = 0.0;
  nav::RangingMeasurements z;
  for (int trial = 0; trial < N; ++trial) {
    RangingReceiver rx(spec, Rng(kSeed, static_cast<std::uint64_t>(trial), stream::gnss_noise));
    rx.measure(4.0, sky.r_ea_e, sky.v_ea_e, sky.sats, sky.el, z);
    const nav::LeastSquaresFix fix = nav::least_squares_fix(sky.sats, z, var);
    ASSERT_TRUE(fix.converged);
    Eigen::Vector4d er, ev;
    er << fix.r_ea_e - sky.r_ea_e, fix.clock_offset - (10000.0 + 100.0 * 4.0);
    ev << fix.v_ea_e - sky.v_ea_e, fix.clock_drift - 100.0;
    nees_r += er.dot(fix.P_position_clock.llt().solve(er));
    nees_v += ev.dot(fix.P_velocity_drift.llt().solve(ev));
  }
  const analysis::Interval b = analysis::anees_interval(N, 4, 0.999);
  EXPECT_TRUE(b.contains(nees_r / N)) << nees_r / N;
  EXPECT_TRUE(b.contains(nees_v / N)) << nees_v / N;
}

}  // namespace
}  // namespace navmc::sim
