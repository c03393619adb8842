// `navmc check` prints the effective values of every key (config/effective.cpp).
// The block is scenario YAML: loaded back over the original file (which then
// only contributes what the block leaves out: the trajectory segments) it must
// give the same scenario, for every shipped scenario. This is what makes the
// printout trustworthy: a key printed in the wrong unit or frame, or a default
// that differs from the one used, changes the reloaded scenario.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>
#include <string>

#include "config/scenario.hpp"

namespace fs = std::filesystem;
using navmc::app::Scenario;

namespace {

void expect_near3(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const std::string& what) {
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(a(i), b(i), 1e-8 * std::max(std::abs(a(i)), 1e-300) + 1e-300) << what << "[" << i << "]";
}
void expect_near33(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b, const std::string& what) {
  for (int i = 0; i < 3; ++i) expect_near3(a.row(i).transpose(), b.row(i).transpose(), what + "[" + std::to_string(i) + "]");
}
void expect_same_triad(const navmc::sim::SensorSpec& a, const navmc::sim::SensorSpec& b, const std::string& w) {
  expect_near3(a.bias.sigma, b.bias.sigma, w + ".bias.sigma");
  expect_near3(a.bias.value, b.bias.value, w + ".bias.value");
  expect_near3(a.bias_instability.sigma, b.bias_instability.sigma, w + ".bias_instability.sigma");
  EXPECT_NEAR(a.bias_instability.correlation_time, b.bias_instability.correlation_time,
              1e-8 * a.bias_instability.correlation_time);
  expect_near3(a.random_walk, b.random_walk, w + ".random_walk");
  expect_near3(a.noise, b.noise, w + ".noise");
  expect_near3(a.scale_factor.sigma, b.scale_factor.sigma, w + ".scale_factor.sigma");
  expect_near33(a.cross_coupling.sigma, b.cross_coupling.sigma, w + ".cross_coupling.sigma");
  expect_near3(a.quantization, b.quantization, w + ".quantization");
  expect_near3(a.range, b.range, w + ".range");
}
void expect_same_imu(const navmc::sim::ImuSpec& a, const navmc::sim::ImuSpec& b, const std::string& w) {
  EXPECT_DOUBLE_EQ(a.rate_hz, b.rate_hz);
  expect_same_triad(a.accel, b.accel, w + ".accel");
  expect_same_triad(a.gyro, b.gyro, w + ".gyro");
  expect_near33(a.gyro.g_sensitivity.sigma, b.gyro.g_sensitivity.sigma, w + ".gyro.g_sensitivity.sigma");
}
void expect_same_gnss(const navmc::sim::GnssSpec& a, const navmc::sim::GnssSpec& b, const std::string& w) {
  EXPECT_EQ(a.enabled, b.enabled) << w;
  EXPECT_DOUBLE_EQ(a.rate_hz, b.rate_hz) << w;
  expect_near3(a.position_noise, b.position_noise, w + ".position_noise");
  expect_near3(a.velocity_noise, b.velocity_noise, w + ".velocity_noise");
  expect_near3(a.lever_arm_b, b.lever_arm_b, w + ".lever_arm");
  ASSERT_EQ(a.outages.size(), b.outages.size()) << w;
  for (std::size_t i = 0; i < a.outages.size(); ++i) {
    EXPECT_DOUBLE_EQ(a.outages[i].start, b.outages[i].start);
    EXPECT_DOUBLE_EQ(a.outages[i].duration, b.outages[i].duration);
  }
}
void expect_same_initial(const navmc::app::InitialErrorSpec& a, const navmc::app::InitialErrorSpec& b,
                         const std::string& w) {
  expect_near3(a.attitude_sigma, b.attitude_sigma, w + ".attitude");
  expect_near3(a.velocity_sigma, b.velocity_sigma, w + ".velocity");
  expect_near3(a.position_sigma, b.position_sigma, w + ".position");
  expect_near3(a.position_value, b.position_value, w + ".position.value");
}

class EffectiveValues : public ::testing::TestWithParam<std::string> {};

TEST_P(EffectiveValues, ReloadGivesTheSameScenario) {
  const std::string file = std::string(NAVMC_SOURCE_DIR) + "/scenarios/" + GetParam();
  const Scenario s1 = navmc::app::load_scenario(file);
  const std::string block = navmc::app::describe_effective(s1);
  // Every key appears, including those the file leaves to defaults.
  for (const char* key : {"covariance_interval:", "bias_model:", "consider:", "gravity_gradient:", "use_velocity:", "g_sensitivity:",
                          "quantization:", "correlated_position_error", "gate", "transition:", "per_trial:"})
    EXPECT_NE(block.find(key), std::string::npos) << key;
  const fs::path dir = fs::temp_directory_path() / ("navmc-effective-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path reload = dir / fs::path(GetParam()).filename();
  {
    std::ofstream out(reload);
    out << "include: " << file << "\n" << block;
  }
  const Scenario s2 = navmc::app::load_scenario(reload.string());
  fs::remove_all(dir);
  EXPECT_EQ(s1.name, s2.name);
  EXPECT_DOUBLE_EQ(s1.duration, s2.duration);
  EXPECT_EQ(s1.trials, s2.trials);
  EXPECT_EQ(s1.seed, s2.seed);
  EXPECT_NEAR(s1.trajectory.start.latitude, s2.trajectory.start.latitude, 1e-12);
  EXPECT_NEAR(s1.trajectory.start.heading, s2.trajectory.start.heading, 1e-12);
  EXPECT_DOUBLE_EQ(s1.trajectory.start.speed, s2.trajectory.start.speed);
  expect_same_imu(s1.imu, s2.imu, "imu");
  expect_same_imu(s1.filter.model_imu, s2.filter.model_imu, "filter.model.imu");
  expect_same_gnss(s1.gnss, s2.gnss, "gnss");
  expect_same_gnss(s1.filter.model_gnss, s2.filter.model_gnss, "filter.model.gnss");
  expect_same_initial(s1.initial_errors, s2.initial_errors, "initial_errors");
  expect_same_initial(s1.filter.model_initial, s2.filter.model_initial, "filter.model.initial_errors");
  EXPECT_EQ(s1.filter.options.architecture, s2.filter.options.architecture);
  EXPECT_EQ(s1.filter.options.states, s2.filter.options.states);
  EXPECT_EQ(s1.filter.options.discretization, s2.filter.options.discretization);
  EXPECT_EQ(s1.filter.options.covariance_interval, s2.filter.options.covariance_interval);
  EXPECT_EQ(s1.filter.options.bias_model, s2.filter.options.bias_model);
  EXPECT_EQ(s1.filter.options.consider, s2.filter.options.consider);
  EXPECT_EQ(s1.filter.use_velocity, s2.filter.use_velocity);
  EXPECT_DOUBLE_EQ(s1.output.rate_hz, s2.output.rate_hz);
  EXPECT_EQ(s1.output.per_trial, s2.output.per_trial);
  // Land vehicle (car-odometer.yaml): the vehicle, its model and the aids.
  for (const auto* v : {&s1.vehicle, &s1.filter.model_vehicle}) {
    const auto& w = v == &s1.vehicle ? s2.vehicle : s2.filter.model_vehicle;
    EXPECT_EQ(v->present, w.present);
    expect_near3(v->mounting_sigma, w.mounting_sigma, "vehicle.mounting.sigma");
    expect_near3(v->mounting_value, w.mounting_value, "vehicle.mounting.value");
    EXPECT_NEAR(v->lateral_noise, w.lateral_noise, 1e-12);
    EXPECT_NEAR(v->vertical_noise, w.vertical_noise, 1e-12);
    EXPECT_NEAR(v->zero_velocity_noise, w.zero_velocity_noise, 1e-12);
    EXPECT_NEAR(v->zero_rate_noise, w.zero_rate_noise, 1e-15);
    EXPECT_EQ(v->odometer.enabled, w.odometer.enabled);
    EXPECT_NEAR(v->odometer.rate_hz, w.odometer.rate_hz, 1e-9);
    expect_near3(v->odometer.lever_arm_b, w.odometer.lever_arm_b, "vehicle.odometer.lever_arm");
    EXPECT_NEAR(v->odometer.scale_factor_sigma, w.odometer.scale_factor_sigma, 1e-12);
    EXPECT_NEAR(v->odometer.noise, w.odometer.noise, 1e-12);
    EXPECT_NEAR(v->odometer.quantization, w.odometer.quantization, 1e-12);
  }
  const auto &a1 = s1.filter.aiding, &a2 = s2.filter.aiding;
  EXPECT_EQ(a1.odometer, a2.odometer);
  EXPECT_EQ(a1.nonholonomic, a2.nonholonomic);
  EXPECT_EQ(a1.zero_velocity, a2.zero_velocity);
  EXPECT_EQ(a1.zero_angular_rate, a2.zero_angular_rate);
  EXPECT_NEAR(a1.rate_hz, a2.rate_hz, 1e-9);
  EXPECT_EQ(a1.detection, a2.detection);
  EXPECT_EQ(s1.filter.options.vehicle_states, s2.filter.options.vehicle_states);
}

INSTANTIATE_TEST_SUITE_P(Shipped, EffectiveValues,
                         ::testing::Values("default.yaml", "mismatch/default-15-random-walk.yaml",
                                           "mismatch/free-inertial.yaml", "mismatch/urban-canyon.yaml", "aircraft.yaml",
                                           "mismatch/aircraft-15-states.yaml", "mismatch/uav-consumer.yaml",
                                           "car-odometer.yaml"),
                         [](const auto& info) {
                           std::string n = info.param.substr(0, info.param.find('.'));
                           for (char& c : n)
                             if (c == '-' || c == '/') c = '_';
                           return n;
                         });

}  // namespace
