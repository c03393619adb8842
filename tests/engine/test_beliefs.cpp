// The filter's beliefs (engine/beliefs.hpp) computed by hand for the default
// scenario (tactical preset, scenarios/presets/tactical.yaml; GNSS and initial
// errors of scenarios/mismatch/default-15-random-walk.yaml, the default car with the plain 15-state filter), with the unit conversions written out
// here, not taken from navmc's unit parser.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "analysis/metrics/chi_square.hpp"
#include "config/scenario.hpp"
#include "engine/beliefs.hpp"
#include "nav/core/earth.hpp"
#include "nav/ins/error_state.hpp"
#include "sim/imu/imu_model.hpp"

using namespace navmc;

namespace {

constexpr double pi = 3.14159265358979323846;
constexpr double deg = pi / 180.0;
constexpr double deg_per_h = deg / 3600.0;
constexpr double ug = 9.80665e-6;  // the standard gravity of "g" (tactical.yaml's ug)
constexpr double ppm = 1e-6;

std::string scenario(const std::string& f) { return std::string(NAVMC_SOURCE_DIR) + "/scenarios/" + f; }

// Relative comparison to a few ulps: the hand formulas add the same terms.
void expect_near_rel(double got, double want, const std::string& what) {
  EXPECT_NEAR(got, want, 1e-14 * std::abs(want)) << what;
}

}  // namespace

TEST(Beliefs, DefaultScenarioByHand) {
  const app::Scenario s = app::load_scenario(scenario("mismatch/default-15-random-walk.yaml"));
  const engine::FilterBeliefs b = engine::make_beliefs(s);

  // Structure: as written in the scenario (closed loop, biases, trapezoidal),
  // the scenario defaults otherwise (full gravity gradient, interval 20).
  EXPECT_EQ(b.config.architecture, nav::Architecture::closed_loop);
  EXPECT_EQ(b.config.states, nav::StateSet::biases);
  EXPECT_EQ(b.config.discretization, nav::Discretization::trapezoidal);
  EXPECT_EQ(b.config.gravity_gradient, nav::GravityGradient::full);
  EXPECT_EQ(b.config.covariance_interval, 20);
  EXPECT_EQ(b.config.gate_threshold, 0.0);  // no gate declared
  EXPECT_TRUE(b.fuse_velocity);
  EXPECT_EQ(b.measurement_dim, 6);
  EXPECT_EQ(b.config.lever_arm_b, Eigen::Vector3d(0.5, 0.0, -1.2));

  // P0 of the navigation errors: sigma^2 (no value given) per NED axis.
  const Eigen::Vector3d att(0.05 * deg, 0.05 * deg, 0.5 * deg);
  for (int i = 0; i < 3; ++i) {
    expect_near_rel(b.prior.attitude_ned(i), att(i) * att(i), "attitude");
    expect_near_rel(b.prior.velocity_ned(i), 0.1 * 0.1, "velocity");
    expect_near_rel(b.prior.position_ned(i), 2.0 * 2.0, "position");
  }
  // P0 of the biases: turn-on sigma^2 + the Gauss-Markov instability's steady sigma^2.
  const Eigen::Vector3d ba(900 * ug, 1300 * ug, 800 * ug), bg(9 * deg_per_h, 13 * deg_per_h, 8 * deg_per_h);
  const double gm_a = 5.0e-5, gm_g = 3.5 * deg_per_h;
  for (int i = 0; i < 3; ++i) {
    expect_near_rel(b.prior.accel_bias(i), ba(i) * ba(i) + gm_a * gm_a, "accel bias");
    expect_near_rel(b.prior.gyro_bias(i), bg(i) * bg(i) + gm_g * gm_g, "gyro bias");
  }
  // Scale factors and cross-couplings (unused by 15 states, but believed).
  const Eigen::Vector3d sa(500 * ppm, 600 * ppm, 450 * ppm), sg(400 * ppm, 300 * ppm, 350 * ppm);
  for (int i = 0; i < 3; ++i) {
    expect_near_rel(b.prior.accel_scale(i), sa(i) * sa(i), "accel scale factor");
    expect_near_rel(b.prior.gyro_scale(i), sg(i) * sg(i), "gyro scale factor");
  }
  // Off-diagonal order xy, xz, yx, yz, zx, zy; a zero sigma takes the 1e-16 floor.
  const double ma[6] = {300, 200, 150, 250, 250, 100}, mg[6] = {300, 250, 0, 150, 0, 0};
  for (int k = 0; k < 6; ++k) {
    expect_near_rel(b.prior.accel_cross(k), ma[k] * ppm * ma[k] * ppm, "accel cross-coupling");
    expect_near_rel(b.prior.gyro_cross(k), mg[k] > 0 ? mg[k] * ppm * mg[k] * ppm : 1e-16, "gyro cross-coupling");
  }

  // Q inputs: noise root-PSDs, and the random-walk stand-in for the 100 s
  // Gauss-Markov instability, PSD 2 sigma^2 / tau (the bias random walk is 0).
  const double vrw = 100 * ug, arw = 0.01 * deg / 60.0;  // 100 ug/sqrt(Hz); 0.01 deg/sqrt(h)
  for (int i = 0; i < 3; ++i) {
    expect_near_rel(b.config.imu.accel_noise(i), vrw, "VRW");
    expect_near_rel(b.config.imu.gyro_noise(i), arw, "ARW");
    expect_near_rel(b.config.imu.accel_bias_psd(i), 2 * gm_a * gm_a / 100.0, "accel bias PSD");
    expect_near_rel(b.config.imu.gyro_bias_psd(i), 2 * gm_g * gm_g / 100.0, "gyro bias PSD");
  }
  EXPECT_EQ(b.config.bias_model, nav::BiasModel::random_walk);
  EXPECT_EQ(nav::state_layout(b.config).size, 15);

  // R: the receiver's NED position and velocity noise, squared.
  const Eigen::Vector3d rp(1.5, 1.5, 3.0);
  for (int i = 0; i < 3; ++i) {
    expect_near_rel(b.gnss_position_var_ned(i), rp(i) * rp(i), "R position");
    expect_near_rel(b.gnss_velocity_var_ned(i), 0.05 * 0.05, "R velocity");
  }
}

TEST(Beliefs, GaussMarkovBiasStateAndGate) {
  // Gauss-Markov states beside a turn-on bias: the bias state keeps the
  // turn-on variance (and the bias random walk as its PSD), the Gauss-Markov
  // states take the configured tau and steady sigma (P0 = sigma^2).
  const app::Scenario s = app::load_scenario(
      scenario("mismatch/default-15-random-walk.yaml"),
      {"imu.preset=ideal", "imu.gyro.bias.sigma=1 deg/h", "imu.gyro.bias_instability.sigma=2 deg/h",
       "imu.gyro.bias_instability.correlation_time=300 s", "imu.gyro.random_walk=0.1 deg/h/sqrt(h)",
       "filter.bias_model=gauss_markov", "filter.gate.probability=0.999", "filter.use_velocity=false"});
  const engine::FilterBeliefs b = engine::make_beliefs(s);
  EXPECT_EQ(b.config.bias_model, nav::BiasModel::gauss_markov);
  const nav::StateLayout L = nav::state_layout(b.config);
  EXPECT_EQ(L.size, 21);
  EXPECT_EQ(L.gma, 15);
  EXPECT_EQ(L.gmg, 18);
  EXPECT_EQ(b.config.imu.gyro_bias_tau, 300.0);
  for (int i = 0; i < 3; ++i) {
    expect_near_rel(b.config.imu.gyro_bias_gm_sigma(i), 2 * deg_per_h, "GM sigma");
    const double rrw = 0.1 * deg_per_h / 60.0;  // deg/h/sqrt(h) -> rad/s/sqrt(s)
    expect_near_rel(b.config.imu.gyro_bias_psd(i), rrw * rrw, "RRW PSD");
    expect_near_rel(b.prior.gyro_bias(i), deg_per_h * deg_per_h, "turn-on variance");
    expect_near_rel(b.prior.gyro_gm(i), 4 * deg_per_h * deg_per_h, "GM steady variance");
  }
  const Eigen::Matrix<double, 21, 21> P0 = engine::initial_covariance<21>(b.prior, nav::C_e_n(0.7, 0.1), L);
  expect_near_rel(P0(L.gmg + 1, L.gmg + 1), 4 * deg_per_h * deg_per_h, "P0 of the GM state");
  expect_near_rel(P0(nav::ix::bg + 1, nav::ix::bg + 1), deg_per_h * deg_per_h, "P0 of the bias state");
  // Position only: 3 dof; the gate is the chi-square(3) 99.9% quantile, 16.266 (standard chi-square tables).
  EXPECT_FALSE(b.fuse_velocity);
  EXPECT_EQ(b.measurement_dim, 3);
  EXPECT_NEAR(b.config.gate_threshold, 16.266, 1e-3);
}

TEST(Beliefs, GateDofIsThatOfTheFusedInnovation) {
  // use_velocity asks for velocity, but a receiver without it gives a
  // position-only (3-dof) innovation, and the gate tests that one.
  const app::Scenario s =
      app::load_scenario(scenario("default.yaml"), {"gnss.velocity=false", "filter.gate.probability=0.999"});
  const engine::FilterBeliefs b = engine::make_beliefs(s);
  EXPECT_TRUE(s.filter.use_velocity);
  EXPECT_FALSE(b.fuse_velocity);
  EXPECT_EQ(b.measurement_dim, 3);
  EXPECT_NEAR(b.config.gate_threshold, 16.266, 1e-3);  // chi-square(3), not chi-square(6) (27.877)
}

TEST(Beliefs, InitialCovarianceRotatesNedToEcef) {
  engine::PriorVariances p;
  p.attitude_ned = {1e-6, 2e-6, 3e-6};
  p.velocity_ned = {0.01, 0.02, 0.03};
  p.position_ned = {1.0, 4.0, 9.0};
  p.accel_bias = {1e-8, 2e-8, 3e-8};
  p.gyro_bias = {1e-12, 2e-12, 3e-12};
  const double lat = 45 * deg, lon = 7 * deg;
  const Eigen::Matrix3d C_e_n = nav::C_e_n(lat, lon);
  const Eigen::Matrix<double, 15, 15> P = engine::initial_covariance<15>(p, C_e_n, nav::standard_layout(15));
  // Rotated back to NED the blocks are the diagonal variances; the ECEF
  // vertical (up = -D) of the position block is sigma_D^2 along the geodetic normal.
  const Eigen::Matrix3d Ppos_ned = C_e_n * P.block<3, 3>(nav::ix::pos, nav::ix::pos) * C_e_n.transpose();
  EXPECT_NEAR((Ppos_ned - Eigen::Vector3d(1.0, 4.0, 9.0).asDiagonal().toDenseMatrix()).cwiseAbs().maxCoeff(), 0.0, 1e-14);
  const Eigen::Vector3d up(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat));
  EXPECT_NEAR(up.dot(P.block<3, 3>(nav::ix::pos, nav::ix::pos) * up), 9.0, 1e-13);
  EXPECT_EQ(P(nav::ix::ba + 2, nav::ix::ba + 2), 3e-8);
  EXPECT_EQ(P(nav::ix::bg + 1, nav::ix::bg + 1), 2e-12);
  EXPECT_EQ((P.block<3, 3>(nav::ix::att, nav::ix::vel).cwiseAbs().maxCoeff()), 0.0);  // uncorrelated blocks
}

TEST(Beliefs, ZeroAngularRateVarianceTakesTheGyroQuantization) {
  // ZARU compares the corrected rate of one IMU interval with zero. The
  // gyro quantizes its increments with the remainder carried
  // (sim/imu/imu_model.hpp), so one interval's rate carries the difference
  // of two residuals, (r_k-1 - r_k) / dt. Measured here on the sim's own gyro
  // at rest, over trials (the same noise draws with and without
  // quantization, so the difference is the quantization alone): the mean
  // square the filter's ZARU R must add to the stationary noise. With the
  // tactical gyro of car-odometer.yaml the noise is far below the step and
  // does not dither: within a trial the residuals follow the constant
  // increment of its own bias, a variance q^2 f (1 - f) / dt^2 (f: the
  // increment's fraction of a step); over trials, whose biases spread f
  // uniformly, q^2 / (6 dt^2), the value R takes.
  const engine::Scenario s = app::load_scenario(scenario("car-odometer.yaml"), {});
  const engine::FilterBeliefs b = engine::make_beliefs(s);
  const double zero_rate = s.filter.model_vehicle.zero_rate_noise;
  sim::ImuSpec with = s.imu, without = s.imu;
  without.gyro.quantization.setZero();
  ASSERT_GT(with.gyro.quantization.minCoeff(), 0.0);
  const double dt = 1.0 / s.imu.rate_hz;
  nav::ImuIncrement rest;  // about the Earth's rate in a level body; any small constant would do
  rest.dtheta_ib_b = Eigen::Vector3d(5.2e-5, 0.0, -5.2e-5) * dt;
  rest.dv_ib_b = Eigen::Vector3d(0.0, 0.0, -9.81) * dt;
  constexpr int kTrials = 1000, kSamples = 200;
  double sum2 = 0.0;
  for (int trial = 0; trial < kTrials; ++trial) {
    sim::ImuSensor q = sim::make_imu_sensor(with, 11, trial), w = sim::make_imu_sensor(without, 11, trial);
    for (int k = 0; k < kSamples; ++k)
      sum2 += ((q.measure(rest).dtheta_ib_b - w.measure(rest).dtheta_ib_b) / dt).squaredNorm();
  }
  const double measured = sum2 / (3.0 * kTrials * kSamples);  // per axis (R is isotropic; the steps are equal)
  const double in_R = b.aiding.zero_angular_rate - zero_rate * zero_rate;
  // over trials f (1 - f) has a relative spread of 45%: 3000 trial-axes give
  // about 0.8% standard error; 4% is five of them
  EXPECT_NEAR(in_R, measured, 0.04 * measured) << "ZARU R's quantization term against the sim's gyro";
  EXPECT_GT(in_R, 0.5 * b.aiding.zero_angular_rate);  // in car-odometer.yaml it is most of R
}
