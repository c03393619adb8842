// Unit parser and configuration tree: conversions against the definitions of
// the units, and the error contract (key path, file:line, did-you-mean); the
// land-vehicle blocks (vehicle:, filter.aiding:) read through it.
#include <gtest/gtest.h>

#include <cmath>

#include "config/node.hpp"
#include "config/units.hpp"
#include "config/vehicle_config.hpp"

using namespace navmc::app;

namespace {
constexpr double kPi = 3.14159265358979323846;
double q(const char* text, const Dim& d) { return parse_quantity_as(text, d); }
}  // namespace

TEST(Units, ConvertsToSi) {
  EXPECT_DOUBLE_EQ(q("2 m", dims::length), 2.0);
  EXPECT_DOUBLE_EQ(q("1.5 km", dims::length), 1500.0);
  EXPECT_DOUBLE_EQ(q("10 min", dims::time), 600.0);
  EXPECT_DOUBLE_EQ(q("100 Hz", dims::frequency), 100.0);
  EXPECT_DOUBLE_EQ(q("45 deg", dims::angle), 45.0 * kPi / 180.0);
  EXPECT_DOUBLE_EQ(q("1 mrad", dims::angle), 1e-3);
  EXPECT_DOUBLE_EQ(q("0.1 m/s", dims::velocity), 0.1);
  EXPECT_DOUBLE_EQ(q("300 ppm", dims::none), 3e-4);
  EXPECT_DOUBLE_EQ(q("0.3 %", dims::none), 3e-3);
  // 0.1 deg/h = 0.1 * (pi/180) / 3600 rad/s
  EXPECT_NEAR(q("0.1 deg/h", dims::angular_rate), 0.1 * kPi / 180.0 / 3600.0, 1e-22);
  // 0.05 deg/sqrt(h) = 0.05 (pi/180) / 60 rad/sqrt(s)
  EXPECT_NEAR(q("0.05 deg/sqrt(h)", dims::angle_random_walk), 0.05 * kPi / 180.0 / 60.0, 1e-20);
  // 25 ug/sqrt(Hz) = 25e-6 * 9.80665 m/s^2 * sqrt(s) = m/s^1.5
  EXPECT_NEAR(q("25 ug/sqrt(Hz)", dims::velocity_random_walk), 25e-6 * 9.80665, 1e-18);
  // the same dimension written as m/s/sqrt(h)
  EXPECT_NEAR(q("0.03 m/s/sqrt(h)", dims::velocity_random_walk), 0.03 / 60.0, 1e-18);
  EXPECT_NEAR(q("9 deg/s", dims::angular_rate), 9 * kPi / 180, 1e-15);
  EXPECT_NEAR(q("1 deg/h/g", dims::g_sensitivity), kPi / 180 / 3600 / 9.80665, 1e-20);
  EXPECT_NEAR(q("2 m/s^2", dims::acceleration), 2.0, 0);
  EXPECT_NEAR(q("1e-4 m/s^2/sqrt(s)", dims::accel_random_walk), 1e-4, 0);
  EXPECT_NEAR(q("1e-4 m/s^3/sqrt(Hz)", dims::accel_random_walk), 1e-4, 0);
  EXPECT_THROW(q("1e-4 m/s^2/sqrt(Hz)", dims::accel_random_walk), UnitError);  // that is a VRW
  EXPECT_NEAR(q("3e-9 m^2/s^5", Dim{4, -10, 0}), 3e-9, 0);
}

TEST(Units, PlainNumberIsSi) {
  EXPECT_DOUBLE_EQ(q("0.25", dims::angle), 0.25);
  EXPECT_DOUBLE_EQ(q("-3e2", dims::length), -300.0);
}

TEST(Units, RejectsWrongDimensionAndGarbage) {
  EXPECT_THROW(q("1 deg", dims::length), UnitError);
  EXPECT_THROW(q("1 m/s", dims::acceleration), UnitError);
  EXPECT_THROW(q("1 furlong", dims::length), UnitError);
  EXPECT_THROW(q("abc", dims::length), UnitError);
  EXPECT_THROW(q("nan", dims::length), UnitError);
  EXPECT_THROW(q("inf m", dims::length), UnitError);
  EXPECT_THROW(q("1 m/", dims::length), UnitError);
  EXPECT_THROW(q("1 sqrt(m", dims::length), UnitError);
  EXPECT_THROW(q("", dims::length), UnitError);
  EXPECT_THROW(q("1e400 m", dims::length), UnitError);
}

TEST(Units, SiUnitNames) {
  EXPECT_EQ(si_unit(dims::acceleration), "m/s^2");
  EXPECT_EQ(si_unit(dims::angle_random_walk), "rad/sqrt(s)");
  EXPECT_EQ(si_unit(dims::velocity_random_walk), "m/s^1.5");
}

TEST(Config, ErrorNamesFileLineAndKeyPath) {
  const auto t = parse_yaml_text("imu:\n  gyro:\n    noise: 1 m\n", "s.yaml");
  const Node root(t, "");
  try {
    root["imu"]["gyro"]["noise"].quantity(dims::angle_random_walk);
    FAIL();
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("s.yaml:3"), std::string::npos) << m;
    EXPECT_NE(m.find("imu.gyro.noise"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

TEST(Config, UnknownKeySuggestsTheClosest) {
  const auto t = parse_yaml_text("gnss:\n  rate: 1 Hz\n  lever_arn: [0, 0, 0]\n", "s.yaml");
  try {
    Node(t, "")["gnss"].check_keys({"rate", "lever_arm", "outages"});
    FAIL();
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("s.yaml:3"), std::string::npos) << m;
    EXPECT_NE(m.find("did you mean 'lever_arm'"), std::string::npos) << m;
  }
}

TEST(Config, SyntaxErrorHasLine) {
  try {
    parse_yaml_text("a: 1\nb: [1, 2\nc: 3\n", "bad.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml:"), std::string::npos);
  }
}

TEST(Config, DuplicateKeyIsAnError) { EXPECT_THROW(parse_yaml_text("a: 1\na: 2\n", "d.yaml"), ConfigError); }

TEST(Config, MergeAndSetPath) {
  auto base = parse_yaml_text("imu:\n  rate: 100 Hz\n  gyro: {noise: 1 deg/sqrt(h)}\n", "base.yaml");
  const auto over = parse_yaml_text("imu:\n  gyro: {bias: {sigma: 1 deg/h}}\n", "over.yaml");
  merge_into(*base, *over);
  set_path(*base, "imu.accel.bias.value", "[100 ug, 0, 0]");
  const Node imu = Node(base, "")["imu"];
  EXPECT_NEAR(imu["gyro"]["noise"].quantity(dims::angle_random_walk), kPi / 180 / 60, 1e-18);
  EXPECT_TRUE(imu["gyro"].has("bias"));
  const Eigen::Vector3d b = imu["accel"]["bias"]["value"].vector3(dims::acceleration);
  EXPECT_NEAR(b.x(), 100e-6 * 9.80665, 1e-18);
  EXPECT_EQ(b.y(), 0.0);
  // --set errors name the option
  try {
    imu["accel"]["bias"]["value"].at(3);
    FAIL();
  } catch (const ConfigError&) {
  }
  set_path(*base, "imu.gyro.noise", "2 m");
  try {
    Node(base, "")["imu"]["gyro"]["noise"].quantity(dims::angle_random_walk);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--set imu.gyro.noise"), std::string::npos) << e.what();
  }
}

TEST(Config, RangesAndTypes) {
  const auto t = parse_yaml_text("a: -1 s\nb: 2.5\nc: maybe\nd: [1, 2]\n", "r.yaml");
  const Node n(t, "");
  EXPECT_THROW(n["a"].quantity_in(dims::time, 0, 10, true), ConfigError);
  EXPECT_THROW(n["b"].integer(), ConfigError);
  EXPECT_THROW(n["c"].boolean(), ConfigError);
  EXPECT_THROW(n["d"].vector3(dims::length), ConfigError);
  EXPECT_THROW(n["missing"], ConfigError);
  EXPECT_THROW(n["c"].choice({"yes_please", "no"}), ConfigError);
}

TEST(Config, RoundTripThroughYamlText) {
  const auto t = parse_yaml_text("name: x\nimu: {rate: 100 Hz, gyro: {noise: [1, 2, 3]}}\n", "a.yaml");
  const auto back = parse_yaml_text(to_yaml(*t), "b.yaml");
  EXPECT_EQ(Node(back, "")["imu"]["rate"].string(), "100 Hz");
  EXPECT_EQ(Node(back, "")["imu"]["gyro"]["noise"].size(), 3u);
}

// --- the land-vehicle blocks (config/vehicle_config.hpp, issue 20) ---

namespace {
constexpr double kDeg = kPi / 180.0;

Node vehicle_root(const std::string& text) { return Node(parse_yaml_text(text, "v.yaml"), ""); }

// The key path and the file:line of the error that `f` throws.
template <class F>
std::string config_error(F f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

const char* const kVehicle =
    "vehicle:\n"
    "  mounting: {sigma: [0.1 deg, 0.5 deg, 0.5 deg], value: [0, 0, 2 mrad]}\n"
    "  constraint_noise: {lateral: 0.1 m/s, vertical: 0.05 m/s}\n"
    "  stationary_noise: {velocity: 0.005 m/s, angular_rate: 0.005 deg/s}\n"
    "  odometer:\n"
    "    rate: 10 Hz\n"
    "    lever_arm: [-1.2 m, 0.8 m, 0.3 m]\n"
    "    scale_factor: {sigma: 0.5 %, value: 1000 ppm}\n"
    "    noise: 0.02 m/s\n"
    "    quantization: 1 cm\n";
}  // namespace

TEST(VehicleConfig, ConvertsEveryKeyToSi) {
  const navmc::sim::VehicleSpec v = parse_vehicle(vehicle_root(kVehicle)["vehicle"]);
  EXPECT_TRUE(v.present);
  EXPECT_NEAR(v.mounting_sigma.x(), 0.1 * kDeg, 1e-15);
  EXPECT_NEAR(v.mounting_sigma.y(), 0.5 * kDeg, 1e-15);
  EXPECT_NEAR(v.mounting_sigma.z(), 0.5 * kDeg, 1e-15);
  EXPECT_EQ(v.mounting_value.x(), 0.0);
  EXPECT_NEAR(v.mounting_value.z(), 2e-3, 1e-18);
  EXPECT_DOUBLE_EQ(v.lateral_noise, 0.1);
  EXPECT_DOUBLE_EQ(v.vertical_noise, 0.05);
  EXPECT_DOUBLE_EQ(v.zero_velocity_noise, 0.005);
  EXPECT_NEAR(v.zero_rate_noise, 0.005 * kDeg, 1e-18);
  const navmc::sim::OdometerSpec& o = v.odometer;
  EXPECT_TRUE(o.enabled);
  EXPECT_DOUBLE_EQ(o.rate_hz, 10.0);
  EXPECT_DOUBLE_EQ(o.lever_arm_b.x(), -1.2);
  EXPECT_DOUBLE_EQ(o.lever_arm_b.y(), 0.8);
  EXPECT_DOUBLE_EQ(o.lever_arm_b.z(), 0.3);
  EXPECT_NEAR(o.scale_factor_sigma, 0.005, 1e-18);  // 0.5 %
  EXPECT_NEAR(o.scale_factor_value, 1e-3, 1e-18);   // 1000 ppm
  EXPECT_DOUBLE_EQ(o.noise, 0.02);
  EXPECT_NEAR(o.quantization, 0.01, 1e-18);
}

TEST(VehicleConfig, DefaultsAndBroadcast) {
  // An empty block: a vehicle with no mounting error, perfect constraints and no odometer.
  const navmc::sim::VehicleSpec e = parse_vehicle(vehicle_root("vehicle: {}\n")["vehicle"]);
  EXPECT_TRUE(e.present);
  EXPECT_TRUE(e.mounting_sigma.isZero(0.0));
  EXPECT_TRUE(e.mounting_value.isZero(0.0));
  EXPECT_EQ(e.lateral_noise, 0.0);
  EXPECT_EQ(e.zero_rate_noise, 0.0);
  EXPECT_FALSE(e.odometer.enabled);
  // A scalar mounting sigma applies to roll, pitch and yaw; an odometer with only its rate.
  const navmc::sim::VehicleSpec b =
      parse_vehicle(vehicle_root("vehicle: {mounting: {sigma: 1 deg}, odometer: {rate: 5 Hz}}\n")["vehicle"]);
  EXPECT_NEAR(b.mounting_sigma.x(), kDeg, 1e-15);
  EXPECT_NEAR(b.mounting_sigma.z(), kDeg, 1e-15);
  EXPECT_TRUE(b.odometer.enabled);
  EXPECT_DOUBLE_EQ(b.odometer.rate_hz, 5.0);
  EXPECT_TRUE(b.odometer.lever_arm_b.isZero(0.0));
  EXPECT_EQ(b.odometer.scale_factor_sigma, 0.0);
  EXPECT_EQ(b.odometer.quantization, 0.0);
  // No block at all: the scenario's VehicleSpec{} is "no vehicle".
  EXPECT_FALSE(navmc::sim::VehicleSpec{}.present);
}

TEST(VehicleConfig, MatchedModelDefaultsToTheVehicleAndMergesOverrides) {
  // filter.model.vehicle is the truth's block with the model's keys on top
  // (the loader's merge, scenario_from_tree, as for filter.model.gnss).
  const auto truth = parse_yaml_text(kVehicle, "v.yaml");
  const Node t(truth, "");
  const navmc::sim::VehicleSpec v = parse_vehicle(t["vehicle"]);
  {
    const TreePtr model = t["vehicle"].tree()->clone();
    const navmc::sim::VehicleSpec m = parse_vehicle(Node(model, "filter.model.vehicle"));
    EXPECT_EQ(m.mounting_sigma, v.mounting_sigma);
    EXPECT_EQ(m.lateral_noise, v.lateral_noise);
    EXPECT_EQ(m.odometer.scale_factor_sigma, v.odometer.scale_factor_sigma);
    EXPECT_EQ(m.odometer.rate_hz, v.odometer.rate_hz);
  }
  const TreePtr model = t["vehicle"].tree()->clone();
  merge_into(*model, *parse_yaml_text("constraint_noise: {lateral: 0.3 m/s}\nodometer: {scale_factor: {sigma: 1 %}}\n",
                                      "m.yaml"));
  const navmc::sim::VehicleSpec m = parse_vehicle(Node(model, "filter.model.vehicle"));
  EXPECT_DOUBLE_EQ(m.lateral_noise, 0.3);                   // overridden
  EXPECT_DOUBLE_EQ(m.vertical_noise, 0.05);                 // from the vehicle
  EXPECT_NEAR(m.odometer.scale_factor_sigma, 0.01, 1e-18);  // overridden
  EXPECT_NEAR(m.odometer.scale_factor_value, 1e-3, 1e-18);  // from the vehicle
  EXPECT_DOUBLE_EQ(m.odometer.noise, 0.02);
}

TEST(VehicleConfig, ErrorsNameTheKeyPath) {
  auto error = [](const std::string& text) {
    return config_error([&] { (void)parse_vehicle(vehicle_root(text)["vehicle"]); });
  };
  std::string m = error("vehicle:\n  constraint_noise: {lateral: -0.1 m/s}\n");
  EXPECT_NE(m.find("v.yaml:2"), std::string::npos) << m;
  EXPECT_NE(m.find("vehicle.constraint_noise.lateral"), std::string::npos) << m;
  EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  m = error("vehicle:\n  mounting: {sigma: 1 m}\n");  // a length is not an angle
  EXPECT_NE(m.find("vehicle.mounting.sigma"), std::string::npos) << m;
  m = error("vehicle:\n  mounting: {sigma: [-1 deg, 0, 0]}\n");
  EXPECT_NE(m.find("vehicle.mounting.sigma"), std::string::npos) << m;
  m = error("vehicle:\n  stationary_noise: {angular_rate: 1 m/s}\n");
  EXPECT_NE(m.find("vehicle.stationary_noise.angular_rate"), std::string::npos) << m;
  m = error("vehicle:\n  odometer: {lever_arm: [0, 0, 0]}\n");  // rate is required
  EXPECT_NE(m.find("vehicle.odometer: missing required key 'rate'"), std::string::npos) << m;
  m = error("vehicle:\n  odometer: {rate: 0 Hz}\n");
  EXPECT_NE(m.find("vehicle.odometer.rate"), std::string::npos) << m;
  m = error("vehicle:\n  odometer: {rate: 10 Hz, scale_factor: {sigma: 1 deg}}\n");
  EXPECT_NE(m.find("vehicle.odometer.scale_factor.sigma"), std::string::npos) << m;
  m = error("vehicle:\n  odometer: {rate: 10 Hz, scale_factor: {value: -100 %}}\n");
  EXPECT_NE(m.find("vehicle.odometer.scale_factor.value"), std::string::npos) << m;
  m = error("vehicle:\n  odometer: {rate: 10 Hz, quantization: -1 cm}\n");
  EXPECT_NE(m.find("vehicle.odometer.quantization"), std::string::npos) << m;
  m = error("vehicle:\n  odometer: {rate: 10 Hz, noise: -0.1 m/s}\n");
  EXPECT_NE(m.find("vehicle.odometer.noise"), std::string::npos) << m;
  m = error("vehicle:\n  odometr: {rate: 10 Hz}\n");
  EXPECT_NE(m.find("did you mean 'odometer'"), std::string::npos) << m;
}

TEST(AidingConfig, ParsesAidsRateAndDetection) {
  const Node root = vehicle_root(
      "aiding:\n"
      "  odometer: true\n"
      "  nonholonomic: true\n"
      "  zero_velocity: true\n"
      "  zero_angular_rate: false\n"
      "  rate: 5 Hz\n"
      "  stationary: {detection: imu, window: 0.5 s, accel_std: 0.02 m/s^2, gyro_rate: 0.5 deg/s}\n");
  const navmc::engine::AidingSpec a = parse_aiding(root["aiding"]);
  EXPECT_TRUE(a.odometer);
  EXPECT_TRUE(a.nonholonomic);
  EXPECT_TRUE(a.zero_velocity);
  EXPECT_FALSE(a.zero_angular_rate);
  EXPECT_TRUE(a.vehicle_states());
  EXPECT_DOUBLE_EQ(a.rate_hz, 5.0);
  EXPECT_EQ(a.detection, navmc::engine::StationaryDetection::imu);
  EXPECT_DOUBLE_EQ(a.detector.window, 0.5);
  EXPECT_DOUBLE_EQ(a.detector.accel_std, 0.02);
  EXPECT_NEAR(a.detector.gyro_rate, 0.5 * kDeg, 1e-16);
  // Defaults: no aid, 10 Hz, scenario detection, the detector's own thresholds.
  const navmc::engine::AidingSpec d = parse_aiding(vehicle_root("aiding: {}\n")["aiding"]);
  EXPECT_FALSE(d.any());
  EXPECT_FALSE(d.vehicle_states());
  EXPECT_DOUBLE_EQ(d.rate_hz, 10.0);
  EXPECT_EQ(d.detection, navmc::engine::StationaryDetection::scenario);
  EXPECT_EQ(d.detector.window, navmc::nav::StationarityThresholds{}.window);
  EXPECT_EQ(d.detector.gyro_rate, navmc::nav::StationarityThresholds{}.gyro_rate);
  // ZUPT / ZARU alone add no vehicle states.
  EXPECT_FALSE(parse_aiding(vehicle_root("aiding: {zero_velocity: true}\n")["aiding"]).vehicle_states());
}

TEST(AidingConfig, ErrorsNameTheKeyPath) {
  auto error = [](const std::string& text) {
    return config_error([&] { (void)parse_aiding(vehicle_root(text)["aiding"]); });
  };
  std::string m = error("aiding:\n  stationary: {detection: lidar}\n");
  EXPECT_NE(m.find("v.yaml:2"), std::string::npos) << m;
  EXPECT_NE(m.find("aiding.stationary.detection"), std::string::npos) << m;
  EXPECT_NE(m.find("scenario"), std::string::npos) << m;  // the choices are listed
  m = error("aiding:\n  stationary: {window: -1 s}\n");
  EXPECT_NE(m.find("aiding.stationary.window"), std::string::npos) << m;
  m = error("aiding:\n  stationary: {accel_std: 0}\n");
  EXPECT_NE(m.find("aiding.stationary.accel_std"), std::string::npos) << m;
  m = error("aiding:\n  stationary: {gyro_rate: 10 deg/h}\n");  // below the Earth rate
  EXPECT_NE(m.find("aiding.stationary.gyro_rate"), std::string::npos) << m;
  m = error("aiding:\n  rate: -10 Hz\n");
  EXPECT_NE(m.find("aiding.rate"), std::string::npos) << m;
  m = error("aiding:\n  odometer: yes please\n");
  EXPECT_NE(m.find("aiding.odometer"), std::string::npos) << m;
  m = error("aiding:\n  zupt: true\n");
  EXPECT_NE(m.find("unknown key 'zupt'"), std::string::npos) << m;
}
