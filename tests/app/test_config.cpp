// Unit parser and configuration tree: conversions against the definitions of
// the units, and the error contract (key path, file:line, did-you-mean).
#include <gtest/gtest.h>

#include <cmath>

#include "app/config/node.hpp"
#include "app/config/units.hpp"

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
