// The imu: and gnss: blocks: every key lands in its field in SI, the error
// contract (key path and file:line in the message), and the preset files
// against the published figures they cite (IMU_GRADES.md).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "config/node.hpp"
#include "config/sensors_config.hpp"
#include "nav/core/constants.hpp"

namespace navmc::app {
namespace {

namespace u = nav::units;
using Eigen::Matrix3d;
using Eigen::Vector3d;

Node block(const std::string& yaml, const char* key) {
  static TreePtr keep;  // the tree must outlive the node
  keep = parse_yaml_text(yaml, "test.yaml");
  return Node(keep, "")[key];
}

sim::ImuSpec imu_of(const std::string& yaml) { return parse_imu(block(yaml, "imu")); }
sim::GnssSpec gnss_of(const std::string& yaml) { return parse_gnss(block(yaml, "gnss")); }

// The message of the ConfigError thrown by f (empty if none).
template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ImuConfig, EveryKeyInSi) {
  const sim::ImuSpec s = imu_of(R"(
imu:
  rate: 200 Hz
  preset: tactical
  accel:
    bias: {sigma: [100 ug, 200 ug, 300 ug], value: 1 mg}
    bias_instability: {sigma: 5.0e-5 m/s^2, correlation_time: 5 min}
    random_walk: 10 ug/sqrt(h)
    noise: 25 ug/sqrt(Hz)
    scale_factor: {sigma: 300 ppm, value: [0, 0.1 %, 0]}
    cross_coupling: {sigma: 1 mrad, value: [[0, 100 ppm, 0], [0, 0, 0], [-2e-4, 0, 0]]}
    quantization: 1.0e-4 m/s
    range: 16 g
  gyro:
    bias: {sigma: 10 deg/h}
    bias_instability: {sigma: [0.1 deg/h, 0.2 deg/h, 0.3 deg/h], correlation_time: 100 s}
    random_walk: 0.01 deg/h/sqrt(h)
    noise: 0.05 deg/sqrt(h)
    scale_factor: {value: [-50 ppm, 0, 0]}
    cross_coupling: {sigma: [[0, 1 mrad, 2 mrad], [0, 0, 3e-3], [0, 0, 0]]}
    g_sensitivity: {sigma: 1 deg/h/g, value: [1 deg/h/g, 0, 0, 0, 2 deg/h/g, 0, 0, 0, 3 deg/h/g]}
    quantization: 2.0e-4 rad/s
    range: 500 deg/s
)");
  EXPECT_EQ(s.rate_hz, 200.0);
  const auto& a = s.accel;
  EXPECT_NEAR((a.bias.sigma - Vector3d(100, 200, 300) * u::ug).norm(), 0, 1e-18);
  EXPECT_NEAR((a.bias.value - Vector3d::Constant(u::mg)).norm(), 0, 1e-18);
  EXPECT_NEAR((a.bias_instability.sigma - Vector3d::Constant(5e-5)).norm(), 0, 1e-18);
  EXPECT_EQ(a.bias_instability.correlation_time, 300.0);
  EXPECT_NEAR(a.random_walk.x(), 10 * u::ug / std::sqrt(u::hour), 1e-18);  // m/s^2/sqrt(s)
  EXPECT_NEAR(a.noise.y(), 25 * u::ug, 1e-18);                             // ug/sqrt(Hz) = ug sqrt(s)
  EXPECT_NEAR((a.scale_factor.sigma - Vector3d::Constant(300 * u::ppm)).norm(), 0, 1e-18);
  EXPECT_NEAR((a.scale_factor.value - Vector3d(0, 1e-3, 0)).norm(), 0, 1e-18);
  Matrix3d cc_sigma = Matrix3d::Constant(1e-3);
  cc_sigma.diagonal().setZero();  // a scalar sigma applies to the off-diagonal elements only
  EXPECT_EQ(a.cross_coupling.sigma, cc_sigma);
  EXPECT_EQ(a.cross_coupling.value(0, 1), 100 * u::ppm);
  EXPECT_EQ(a.cross_coupling.value(2, 0), -2e-4);
  EXPECT_EQ(a.quantization, Vector3d::Constant(1e-4));
  EXPECT_NEAR(a.range.z(), 16 * u::g0, 1e-12);

  const auto& g = s.gyro;
  EXPECT_NEAR(g.bias.sigma.x(), 10 * u::deg_per_hour, 1e-20);
  EXPECT_EQ(g.bias.value, Vector3d::Zero());
  EXPECT_NEAR(g.bias_instability.sigma.z(), 0.3 * u::deg_per_hour, 1e-20);
  EXPECT_NEAR(g.random_walk.x(), 0.01 * u::deg_per_hour / std::sqrt(u::hour), 1e-22);
  EXPECT_NEAR(g.noise.x(), 0.05 * u::deg_per_sqrt_hour, 1e-20);
  EXPECT_NEAR(g.scale_factor.value.x(), -50e-6, 1e-20);
  EXPECT_EQ(g.scale_factor.sigma, Vector3d::Zero());
  EXPECT_NEAR(g.cross_coupling.sigma(0, 2), 2e-3, 1e-18);
  EXPECT_NEAR(g.cross_coupling.sigma(1, 2), 3e-3, 1e-18);
  EXPECT_EQ(g.cross_coupling.sigma(1, 0), 0.0);
  const double dhg = u::deg_per_hour / u::g0;  // 1 deg/h/g in rad/s per m/s^2
  EXPECT_NEAR(g.g_sensitivity.sigma(2, 1), dhg, 1e-22);  // scalar sigma: every element
  EXPECT_NEAR(g.g_sensitivity.value(1, 1), 2 * dhg, 1e-22);
  EXPECT_EQ(g.g_sensitivity.value(0, 1), 0.0);
  // a rate-output step is converted to an increment step with dt = 1/200 s
  EXPECT_NEAR(g.quantization.x(), 2e-4 / 200.0, 1e-22);
  EXPECT_NEAR(g.range.x(), 500 * u::deg, 1e-12);
  EXPECT_NO_THROW(sim::check_imu_spec(s));
}

TEST(ImuConfig, RateIsRequiredAndBounded) {
  EXPECT_NE(error_of([] { imu_of("imu: {gyro: {noise: 0.1 deg/sqrt(h)}}"); }).find("missing required key 'rate'"),
            std::string::npos);
  EXPECT_NE(error_of([] { imu_of("imu: {rate: 0 Hz}"); }).find("imu.rate"), std::string::npos);
  EXPECT_NE(error_of([] { imu_of("imu: {rate: 2.5 kHz}"); }).find("at most 2 kHz"), std::string::npos);
  EXPECT_EQ(imu_of("imu: {rate: 2 kHz}").rate_hz, 2000.0);
  EXPECT_NE(error_of([] { imu_of("imu: {rate: 100 m}"); }).find("imu.rate"), std::string::npos);
}

TEST(ImuConfig, ErrorsNameTheKeyPathAndLine) {
  const std::string neg = error_of([] {
    imu_of("imu:\n  rate: 100 Hz\n  accel:\n    bias: {sigma: [1 mg, -1 mg, 0]}\n");
  });
  EXPECT_NE(neg.find("test.yaml:4"), std::string::npos) << neg;
  EXPECT_NE(neg.find("imu.accel.bias.sigma"), std::string::npos) << neg;
  EXPECT_NE(neg.find(">= 0"), std::string::npos) << neg;

  const std::string unknown = error_of([] { imu_of("imu: {rate: 100 Hz, gyro: {nosie: 0.1 deg/sqrt(h)}}"); });
  EXPECT_NE(unknown.find("unknown key 'nosie'"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("did you mean 'noise'"), std::string::npos) << unknown;

  const std::string unit = error_of([] { imu_of("imu: {rate: 100 Hz, gyro: {noise: 0.1 deg/h}}"); });
  EXPECT_NE(unit.find("imu.gyro.noise"), std::string::npos) << unit;

  // g_sensitivity belongs to the gyros only
  EXPECT_NE(error_of([] { imu_of("imu: {rate: 100 Hz, accel: {g_sensitivity: {sigma: 0}}}"); }).find("unknown key"),
            std::string::npos);
}

TEST(ImuConfig, RejectsInconsistentTerms) {
  // Gauss-Markov sigma without a correlation time, or a non-positive one
  EXPECT_NE(error_of([] { imu_of("imu: {rate: 100 Hz, gyro: {bias_instability: {sigma: 1 deg/h}}}"); })
                .find("needs a correlation_time"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              imu_of("imu: {rate: 100 Hz, gyro: {bias_instability: {sigma: 1 deg/h, correlation_time: 0 s}}}");
            }).find("imu.gyro.bias_instability.correlation_time"),
            std::string::npos);
  // a cross-coupling diagonal is a scale factor: refused
  EXPECT_NE(error_of([] {
              imu_of("imu: {rate: 100 Hz, accel: {cross_coupling: {value: [[1e-3, 0, 0], [0, 0, 0], [0, 0, 0]]}}}");
            }).find("diagonal"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              imu_of("imu: {rate: 100 Hz, accel: {cross_coupling: {sigma: [[0, 1, 1], [1, 1e-3, 1], [1, 1, 0]]}}}");
            }).find("diagonal"),
            std::string::npos);
  // negative root-PSDs, steps and ranges
  EXPECT_NE(error_of([] { imu_of("imu: {rate: 100 Hz, accel: {noise: -1 ug/sqrt(Hz)}}"); }).find(">= 0"),
            std::string::npos);
  EXPECT_NE(error_of([] { imu_of("imu: {rate: 100 Hz, gyro: {quantization: [0, -1e-6 rad, 0]}}"); }).find(">= 0"),
            std::string::npos);
  EXPECT_NE(error_of([] { imu_of("imu: {rate: 100 Hz, gyro: {range: -1 deg/s}}"); }).find(">= 0"), std::string::npos);
  // a cross-coupling in a wrong unit
  EXPECT_NE(error_of([] { imu_of("imu: {rate: 100 Hz, gyro: {cross_coupling: {sigma: 1 m}}}"); })
                .find("imu.gyro.cross_coupling.sigma"),
            std::string::npos);
  // a quantity where a map is expected
  EXPECT_NE(error_of([] { imu_of("imu: {rate: 100 Hz, gyro: {bias: 1 deg/h}}"); }).find("imu.gyro.bias"),
            std::string::npos);
}

TEST(GnssConfig, EveryKeyInSi) {
  const sim::GnssSpec s = gnss_of(R"(
gnss:
  rate: 10 Hz
  position_noise: [1.5 m, 1.5 m, 3 m]
  velocity_noise: 5 cm/s
  lever_arm: [0.5 m, 0 m, -1.2 m]
  correlated_position_error: {sigma: [1 m, 1 m, 2 m], correlation_time: 5 min}
  outages:
    - {start: 300 s, duration: 60 s}
    - {start: 8 min, duration: 0.5 min}
)");
  EXPECT_TRUE(s.enabled);
  EXPECT_TRUE(s.velocity);
  EXPECT_EQ(s.rate_hz, 10.0);
  EXPECT_EQ(s.position_noise, Vector3d(1.5, 1.5, 3));
  EXPECT_NEAR((s.velocity_noise - Vector3d::Constant(0.05)).norm(), 0, 1e-16);
  EXPECT_EQ(s.lever_arm_b, Vector3d(0.5, 0, -1.2));
  EXPECT_EQ(s.correlated_position_error.sigma, Vector3d(1, 1, 2));
  EXPECT_EQ(s.correlated_position_error.correlation_time, 300.0);
  ASSERT_EQ(s.outages.size(), 2u);
  EXPECT_EQ(s.outages[1].start, 480.0);
  EXPECT_EQ(s.outages[1].duration, 30.0);
  EXPECT_TRUE(s.in_outage(300.0));
  EXPECT_FALSE(s.in_outage(360.0));
}

TEST(GnssConfig, SwitchesAndRequiredKeys) {
  const sim::GnssSpec off = gnss_of("gnss: {enabled: false}");
  EXPECT_FALSE(off.enabled);
  const sim::GnssSpec pos_only = gnss_of("gnss: {rate: 1 Hz, position_noise: 2 m, velocity: false}");
  EXPECT_FALSE(pos_only.velocity);
  EXPECT_NE(error_of([] { gnss_of("gnss: {rate: 1 Hz, position_noise: 2 m}"); }).find("velocity_noise"),
            std::string::npos);
  EXPECT_NE(error_of([] { gnss_of("gnss: {position_noise: 2 m, velocity_noise: 0.1 m/s}"); }).find("'rate'"),
            std::string::npos);
  EXPECT_NE(error_of([] { gnss_of("gnss: {rate: 1 Hz, position_noise: -2 m, velocity: false}"); }).find(">= 0"),
            std::string::npos);
  EXPECT_NE(error_of([] { gnss_of("gnss: {rate: 1 Hz, position_noise: 2 m, velocity: false, lever_arm: 1 m}"); })
                .find("gnss.lever_arm"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              gnss_of("gnss: {rate: 1 Hz, position_noise: 2 m, velocity: false, outages: [{start: 10 s, duration: 0 s}]}");
            }).find("gnss.outages[0].duration"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              gnss_of("gnss: {rate: 1 Hz, position_noise: 2 m, velocity: false, correlated_position_error: {sigma: 1 m}}");
            }).find("correlation_time"),
            std::string::npos);
}

TEST(GnssConfig, SatelliteKeysInSi) {
  // gnss.solution: least_squares and every satellite key, in SI; position
  // and velocity noise are then not needed.
  const sim::GnssSpec s = gnss_of(R"(
gnss:
  rate: 2 Hz
  solution: least_squares
  constellation: nominal
  constellation_time_offset: 1 h
  constellation_longitude_offset: 15 deg
  elevation_mask: 15 deg
  pdop_mask: 8
  urban_canyon: {street_width: 18 m, building_height: 30 m}
  signal_in_space: 0.5 m
  ionosphere: 3 m
  troposphere: 0.3 m
  code_noise: 0.7 m
  range_rate_noise: 3 cm/s
  multipath: {sigma: 0.4 m, correlation_time: 20 s}
  receiver_clock: {offset: {value: 100 m, sigma: 1 km}, drift: {sigma: 2 m/s}, phase_psd: 0.01 m^2/s, frequency_psd: 0.04 m^2/s^3}
)");
  EXPECT_TRUE(s.uses_satellites());
  EXPECT_EQ(s.constellation.kind, sim::Constellation::Kind::nominal);
  EXPECT_DOUBLE_EQ(s.constellation.time_offset, 3600.0);
  EXPECT_DOUBLE_EQ(s.constellation.longitude_offset, 15 * u::deg);
  EXPECT_DOUBLE_EQ(s.visibility.elevation_mask, 15 * u::deg);
  EXPECT_DOUBLE_EQ(s.pdop_mask, 8.0);
  EXPECT_TRUE(s.visibility.canyon);
  EXPECT_DOUBLE_EQ(s.visibility.street_width, 18.0);
  EXPECT_DOUBLE_EQ(s.visibility.building_height, 30.0);
  EXPECT_DOUBLE_EQ(s.ranging.sis_sigma, 0.5);
  EXPECT_DOUBLE_EQ(s.ranging.zenith_iono_sigma, 3.0);
  EXPECT_DOUBLE_EQ(s.ranging.zenith_tropo_sigma, 0.3);
  EXPECT_DOUBLE_EQ(s.ranging.code_noise_sigma, 0.7);
  EXPECT_DOUBLE_EQ(s.ranging.range_rate_noise_sigma, 0.03);
  EXPECT_DOUBLE_EQ(s.ranging.multipath.sigma, 0.4);
  EXPECT_DOUBLE_EQ(s.ranging.multipath.correlation_time, 20.0);
  EXPECT_DOUBLE_EQ(s.ranging.clock.offset, 100.0);
  EXPECT_DOUBLE_EQ(s.ranging.clock.offset_sigma, 1000.0);
  EXPECT_DOUBLE_EQ(s.ranging.clock.drift_sigma, 2.0);
  EXPECT_DOUBLE_EQ(s.ranging.clock.phase_psd, 0.01);
  EXPECT_DOUBLE_EQ(s.ranging.clock.frequency_psd, 0.04);
  EXPECT_TRUE(s.position_noise.isZero(0.0));
  // Defaults: Groves' demos (sim/gnss/ranging_errors.hpp), 10 deg mask, no canyon.
  const sim::GnssSpec d = gnss_of("gnss: {rate: 1 Hz, solution: least_squares}\n");
  EXPECT_DOUBLE_EQ(d.visibility.elevation_mask, 10 * u::deg);
  EXPECT_FALSE(d.visibility.canyon);
  EXPECT_DOUBLE_EQ(d.ranging.code_noise_sigma, 1.0);
  EXPECT_DOUBLE_EQ(d.ranging.zenith_iono_sigma, 2.0);
  EXPECT_EQ(d.constellation.kind, sim::Constellation::Kind::nominal);
}

TEST(GnssConfig, SatelliteKeysNeedLeastSquaresAndGoodValues) {
  const std::string mask = error_of([] { gnss_of("gnss:\n  rate: 1 Hz\n  position_noise: 1 m\n  velocity_noise: 0.1 m/s\n  elevation_mask: 5 deg\n"); });
  EXPECT_NE(mask.find("test.yaml:5"), std::string::npos) << mask;
  EXPECT_NE(mask.find("gnss.elevation_mask"), std::string::npos) << mask;
  EXPECT_NE(mask.find("least_squares"), std::string::npos) << mask;
  const std::string bad_solution = error_of([] { gnss_of("gnss: {rate: 1 Hz, solution: tight}\n"); });
  EXPECT_NE(bad_solution.find("gnss.solution"), std::string::npos) << bad_solution;
  const std::string width = error_of([] {
    gnss_of("gnss:\n  rate: 1 Hz\n  solution: least_squares\n  urban_canyon: {street_width: 0 m, building_height: 10 m}\n");
  });
  EXPECT_NE(width.find("gnss.urban_canyon.street_width"), std::string::npos) << width;
  const std::string units = error_of([] { gnss_of("gnss: {rate: 1 Hz, solution: least_squares, code_noise: 1 m/s}\n"); });
  EXPECT_NE(units.find("gnss.code_noise"), std::string::npos) << units;
  const std::string almanac = error_of([] {
    gnss_of("gnss:\n  rate: 1 Hz\n  solution: least_squares\n  constellation: {almanac: /nonexistent/yuma.alm}\n");
  });
  EXPECT_NE(almanac.find("gnss.constellation.almanac"), std::string::npos) << almanac;
  EXPECT_NE(almanac.find("test.yaml:4"), std::string::npos) << almanac;
  const std::string multipath = error_of([] {
    gnss_of("gnss: {rate: 1 Hz, solution: least_squares, multipath: {sigma: 1 m}}\n");
  });
  EXPECT_NE(multipath.find("correlation_time"), std::string::npos) << multipath;
}

TEST(GnssConfig, ValidateAgainstTheScenario) {
  const char* text = R"(
gnss:
  rate: 3 Hz
  position_noise: 2 m
  velocity: false
  outages:
    - {start: 100 s, duration: 60 s}
    - {start: 150 s, duration: 10 s}
    - {start: 900 s, duration: 10 s}
)";
  const Node g = block(text, "gnss");
  sim::GnssSpec s = parse_gnss(g);
  // 100 Hz is not a multiple of 3 Hz
  std::string e = error_of([&] { validate_gnss(s, g, 100.0, 600.0); });
  EXPECT_NE(e.find("gnss.rate"), std::string::npos) << e;
  EXPECT_NE(e.find("integer multiple"), std::string::npos) << e;
  // GNSS faster than the IMU
  s.rate_hz = 200;
  e = error_of([&] { validate_gnss(s, g, 100.0, 600.0); });
  EXPECT_NE(e.find("above the IMU rate"), std::string::npos) << e;
  // overlapping outages (the second starts inside the first)
  s.rate_hz = 2;
  e = error_of([&] { validate_gnss(s, g, 100.0, 1000.0); });
  EXPECT_NE(e.find("gnss.outages[1]"), std::string::npos) << e;
  EXPECT_NE(e.find("overlaps outage 1"), std::string::npos) << e;
  // an outage after the end of the run
  const std::string yaml2 =
      "gnss: {rate: 2 Hz, position_noise: 2 m, velocity: false, outages: [{start: 100 s, duration: 60 s}, "
      "{start: 900 s, duration: 10 s}]}";
  const Node g2 = block(yaml2, "gnss");
  const sim::GnssSpec s2 = parse_gnss(g2);
  e = error_of([&] { validate_gnss(s2, g2, 100.0, 600.0); });
  EXPECT_NE(e.find("gnss.outages[1].start"), std::string::npos) << e;
  EXPECT_NO_THROW(validate_gnss(s2, g2, 100.0, 1000.0));
  // disabled: nothing to check
  sim::GnssSpec s3 = s2;
  s3.enabled = false;
  s3.rate_hz = 7;
  EXPECT_NO_THROW(validate_gnss(s3, g2, 100.0, 10.0));
}

// ---------------------------------------------------------------- preset files

sim::ImuSpec preset(const std::string& name) {
  const std::string path = std::string(NAVMC_SOURCE_DIR) + "/scenarios/presets/" + name + ".yaml";
  static TreePtr keep;
  keep = parse_yaml_file(path);
  return parse_imu(Node(keep, "imu"));
}

TEST(ImuPresets, AllParseAndPassTheModelChecks) {
  for (const char* name : {"ideal", "consumer", "industrial", "tactical", "navigation", "marine"}) {
    SCOPED_TRACE(name);
    sim::ImuSpec s;
    ASSERT_NO_THROW(s = preset(name));
    EXPECT_NO_THROW(sim::check_imu_spec(s));
    EXPECT_EQ(s.rate_hz, 100.0);
  }
}

TEST(ImuPresets, IdealHasNoErrorAtAll) {
  const sim::ImuSpec s = preset("ideal");
  for (const sim::SensorSpec* t : {static_cast<const sim::SensorSpec*>(&s.accel), static_cast<const sim::SensorSpec*>(&s.gyro)}) {
    EXPECT_TRUE(t->bias.sigma.isZero(0) && t->bias.value.isZero(0));
    EXPECT_TRUE(t->bias_instability.sigma.isZero(0));
    EXPECT_TRUE(t->random_walk.isZero(0) && t->noise.isZero(0));
    EXPECT_TRUE(t->scale_factor.sigma.isZero(0) && t->scale_factor.value.isZero(0));
    EXPECT_TRUE(t->cross_coupling.sigma.isZero(0) && t->cross_coupling.value.isZero(0));
    EXPECT_TRUE(t->quantization.isZero(0) && t->range.isZero(0));
  }
  EXPECT_TRUE(s.gyro.g_sensitivity.sigma.isZero(0) && s.gyro.g_sensitivity.value.isZero(0));
}

TEST(ImuPresets, GrovesSetsAreReproducedAsOneSigma) {
  // IMU_GRADES.md, Groves' demo error sets; quantization per 100 Hz sample x 0.01 s.
  const sim::ImuSpec t = preset("tactical");
  EXPECT_NEAR((t.accel.bias.sigma - Vector3d(900, 1300, 800) * u::ug).norm(), 0, 1e-15);
  EXPECT_NEAR((t.gyro.bias.sigma - Vector3d(9, 13, 8) * u::deg_per_hour).norm(), 0, 1e-18);
  EXPECT_NEAR(t.accel.noise.x(), 100 * u::ug, 1e-18);
  EXPECT_NEAR(t.gyro.noise.x(), 0.01 * u::deg_per_sqrt_hour, 1e-20);
  EXPECT_NEAR(t.accel.scale_factor.sigma.y(), 600e-6, 1e-18);
  EXPECT_NEAR(t.accel.cross_coupling.sigma(2, 0), 250e-6, 1e-18);
  EXPECT_NEAR(t.gyro.cross_coupling.sigma(0, 1), 300e-6, 1e-18);
  EXPECT_EQ(t.gyro.cross_coupling.sigma(1, 0), 0.0);
  EXPECT_NEAR(t.gyro.g_sensitivity.sigma(1, 1), 1.9 * u::deg_per_hour / u::g0, 1e-20);
  EXPECT_NEAR(t.accel.quantization.x(), 1e-2 * 0.01, 1e-18);
  EXPECT_NEAR(t.gyro.quantization.x(), 2e-4 * 0.01, 1e-20);
  EXPECT_NEAR(t.gyro.bias_instability.sigma.x(), 3.5 * u::deg_per_hour, 1e-20);  // Aceinna mid

  const sim::ImuSpec c = preset("consumer");
  EXPECT_NEAR(c.accel.bias.sigma.y(), 13000 * u::ug, 1e-15);
  EXPECT_NEAR(c.gyro.bias.sigma.y(), 260 * u::deg_per_hour, 1e-18);
  EXPECT_NEAR(c.gyro.noise.x(), 1.0 * u::deg_per_sqrt_hour, 1e-18);
  EXPECT_NEAR(c.accel.scale_factor.sigma.x(), 0.05, 1e-15);
  EXPECT_NEAR(c.gyro.g_sensitivity.sigma(1, 2), 160 * u::deg_per_hour / u::g0, 1e-18);
  EXPECT_NEAR(c.accel.quantization.x(), 0.1 * 0.01, 1e-18);
  EXPECT_NEAR(c.gyro.bias_instability.sigma.x(), 10 * u::deg_per_hour, 1e-20);  // Aceinna low

  const sim::ImuSpec n = preset("navigation");
  EXPECT_NEAR(n.accel.bias.sigma.y(), 45 * u::ug, 1e-15);
  EXPECT_NEAR(n.gyro.bias.sigma.y(), 0.0013 * u::deg_per_hour, 1e-20);
  EXPECT_NEAR(n.accel.noise.x(), 20 * u::ug, 1e-18);
  EXPECT_NEAR(n.gyro.noise.x(), 0.002 * u::deg_per_sqrt_hour, 1e-20);
  EXPECT_NEAR(n.gyro.scale_factor.sigma.x(), 8e-6, 1e-18);
  EXPECT_TRUE(n.gyro.g_sensitivity.sigma.isZero(0));
  EXPECT_NEAR(n.accel.quantization.x(), 5e-5 * 0.01, 1e-20);
  EXPECT_NEAR(n.gyro.quantization.x(), 1e-6 * 0.01, 1e-22);
  // El-Sheimy & Youssef navigation grade: gyro bias < 0.01 deg/h
  EXPECT_LT(n.gyro.bias_instability.sigma.maxCoeff(), 0.01 * u::deg_per_hour);
  // marine: inside the strategic range 0.0001-0.001 deg/h
  const sim::ImuSpec m = preset("marine");
  EXPECT_LE(m.gyro.bias.sigma.maxCoeff(), 0.001 * u::deg_per_hour);
  EXPECT_GE(m.gyro.bias.sigma.minCoeff(), 0.0001 * u::deg_per_hour);
}

}  // namespace
}  // namespace navmc::app
