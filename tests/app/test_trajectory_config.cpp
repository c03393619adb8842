// The `trajectory:` block parser: the sketch's syntax into a spec that flies
// as written, and the error contract (file:line, key path, before any work).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "config/node.hpp"
#include "config/trajectory_config.hpp"
#include "nav/core/constants.hpp"
#include "sim/trajectory/profile.hpp"
#include "sim/trajectory/segments.hpp"
#include "sim/trajectory/trajectory.hpp"

using namespace navmc;
using namespace navmc::app;
using nav::units::deg;

namespace {

sim::TrajectorySpec parse(const std::string& yaml, double duration = std::numeric_limits<double>::infinity(),
                          const std::string& dir = "") {
  const TreePtr tree = parse_yaml_text(yaml, "test.yaml");
  return parse_trajectory(Node(tree, "")["trajectory"], dir, duration);
}

std::string error(const std::string& yaml, double duration = std::numeric_limits<double>::infinity(),
                  const std::string& dir = "") {
  try {
    (void)parse(yaml, duration, dir);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

const std::string kStart = "trajectory:\n  start: {latitude: 45 deg, longitude: 7 deg, height: 300 m, heading: 30 deg}\n";

}  // namespace

TEST(TrajectoryConfig, SketchExampleParsesAndFliesAsWritten) {
  const std::string yaml = kStart +
                           "  segments:\n"
                           "    - static: 60 s\n"
                           "    - accelerate: {to_speed: 15 m/s, over: 10 s}\n"
                           "    - repeat:\n"
                           "        count: 3\n"
                           "        segments:\n"
                           "          - cruise: 40 s\n"
                           "          - turn: {rate: 9 deg/s, to_heading: 210 deg}\n"
                           "          - cruise: 40 s\n"
                           "          - turn: {rate: -9 deg/s, to_heading: 30 deg}\n"
                           "    - decelerate: {to_speed: 0 m/s, over: 8 s}\n"
                           "    - static: 30 s\n";
  const sim::TrajectorySpec spec = parse(yaml, 600.0);
  EXPECT_NEAR(spec.start.latitude, 45 * deg, 1e-15);
  EXPECT_NEAR(spec.start.heading, 30 * deg, 1e-15);
  EXPECT_EQ(spec.start.speed, 0.0);
  ASSERT_EQ(spec.segments.size(), 5u);
  const auto& rep = std::get<sim::seg::Repeat>(spec.segments[2].motion);
  EXPECT_EQ(rep.count, 3);
  ASSERT_EQ(rep.segments.size(), 4u);
  const auto& turn = std::get<sim::seg::Turn>(rep.segments[3].motion);
  EXPECT_NEAR(*turn.rate, -9 * deg, 1e-15);
  EXPECT_NEAR(*turn.to_heading, 30 * deg, 1e-15);
  // 60 + 10 + 3 * (40 + 21 + 40 + 21) + 8 + 30 s (a 180 deg turn at 9 deg/s with 1 s transitions: 21 s).
  EXPECT_NEAR(sim::natural_duration(spec), 60 + 10 + 3 * 122 + 8 + 30, 1e-9);
  // Flown: at rest at the end, back at the start heading.
  const sim::Truth t = sim::generate_truth(spec, 100.0, sim::natural_duration(spec));
  EXPECT_LT(t.v_eb_n(t.epochs() - 1).norm(), 1e-12);
  EXPECT_NEAR(std::remainder(t.euler(t.epochs() - 1).z() - 30 * deg, 2 * nav::units::pi), 0.0, 1e-12);
}

TEST(TrajectoryConfig, AircraftSegmentsStartOptionsAndTransition) {
  const std::string yaml =
      "trajectory:\n"
      "  start: {latitude: 45 deg, longitude: 7 deg, height: 1000 m, heading: 0 deg, pitch: 2 deg, roll: 0 deg, "
      "speed: 100 m/s}\n"
      "  transition: 2 s\n"
      "  segments:\n"
      "    - turn: {bank: 30 deg, to_heading: 90 deg}\n"
      "    - climb: {rate: 5 m/s, duration: 60 s}\n"
      "    - climb: {pitch: 5 deg, to_height: 2000 m}\n"
      "    - roll: {rate: 60 deg/s, angle: 360 deg, transition: 0.5 s}\n"
      "    - pitch: {rate: -5 deg/s, to: -2 deg}\n"
      "    - turn: {rate: 3 deg/s, coordinated: true, angle: 45 deg}\n"
      "    - descend: {by: 300 m, duration: 60 s}\n"
      "    - cruise: {distance: 2 km}\n";
  const sim::TrajectorySpec spec = parse(yaml);
  EXPECT_EQ(spec.transition, 2.0);
  EXPECT_NEAR(spec.start.pitch, 2 * deg, 1e-15);
  EXPECT_EQ(spec.start.speed, 100.0);
  ASSERT_EQ(spec.segments.size(), 8u);
  EXPECT_EQ(*spec.segments[3].transition, 0.5);
  EXPECT_TRUE(std::get<sim::seg::Turn>(spec.segments[5].motion).coordinated);
  EXPECT_TRUE(std::get<sim::seg::VerticalChange>(spec.segments[6].motion).descend);
  EXPECT_EQ(*std::get<sim::seg::Cruise>(spec.segments[7].motion).distance, 2000.0);
  const sim::SegmentPlan plan = sim::plan_segments(spec, 1e9);
  ASSERT_EQ(plan.pieces.size(), 8u);
  EXPECT_NEAR(plan.pieces[7].duration, 20.0, 1e-12);  // 2 km at 100 m/s
  // climb 5 m/s for 60 s with 2 s transitions: +290 m; then to 2000 m; descend 300 m.
  EXPECT_NEAR(plan.pieces[2].s0.height, 1290.0, 1e-9);
  EXPECT_NEAR(plan.end.height, 1700.0, 1e-9);
  EXPECT_NEAR(plan.end.pitch, -2 * deg, 1e-15);
}

TEST(TrajectoryConfig, WaypointsAndFile) {
  const sim::TrajectorySpec w = parse(
      "trajectory:\n"
      "  start: {latitude: 45 deg, longitude: 7 deg, height: 300 m, heading: 90 deg, speed: 10 m/s}\n"
      "  waypoints:\n"
      "    - {latitude: 45 deg, longitude: 7.01 deg, height: 300 m, speed: 15 m/s}\n"
      "    - {latitude: 45.01 deg, longitude: 7.01 deg, height: 320 m, speed: 15 m/s}\n");
  ASSERT_EQ(w.waypoints.size(), 2u);
  EXPECT_NEAR(w.waypoints[1].height, 320.0, 0.0);
  EXPECT_GT(sim::natural_duration(w), 100.0);
  // A relative file is resolved against the scenario's directory; Groves' profiles load.
  const std::string dir = std::string(NAVMC_SOURCE_DIR) + "/scenarios";
  const sim::TrajectorySpec f = parse("trajectory:\n  file: profiles/Profile_1.csv\n", 60.0, dir);
  EXPECT_EQ(f.file, dir + "/profiles/Profile_1.csv");
  EXPECT_NEAR(sim::natural_duration(f), 60.0, 1e-9);
}

TEST(TrajectoryConfig, ErrorsNameFileLineAndKeyPath) {
  // Unknown keys, with a suggestion.
  EXPECT_EQ(error(kStart + "  segmnts: []\n"), "test.yaml:3: trajectory.segmnts: unknown key 'segmnts' (did you mean 'segments'?)");
  EXPECT_EQ(error(kStart + "  segments:\n    - cruse: 10 s\n"),
            "test.yaml:4: trajectory.segments[0].cruse: unknown key 'cruse' (did you mean 'cruise'?)");
  EXPECT_EQ(error(kStart + "  segments:\n    - turn: {rate: 9 deg/s, to_headng: 90 deg}\n"),
            "test.yaml:4: trajectory.segments[0].turn.to_headng: unknown key 'to_headng' (did you mean 'to_heading'?)");
  // Missing start; a speed below zero; units.
  EXPECT_EQ(error("trajectory:\n  segments: []\n"),
            "test.yaml:2: trajectory: missing required key 'start' (latitude, longitude, height, heading)");
  EXPECT_EQ(error("trajectory:\n  start: {latitude: 45 deg, longitude: 7 deg, height: 300 m, heading: 30 deg, speed: -3 m/s}\n"),
            "test.yaml:2: trajectory.start.speed: speed below zero");
  EXPECT_NE(error(kStart + "  segments:\n    - accelerate: {to_speed: -1 m/s, over: 3 s}\n")
                .find("test.yaml:4: trajectory.segments[0].accelerate.to_speed: speed below zero"),
            std::string::npos);
  EXPECT_NE(error("trajectory:\n  start: {latitude: 95 deg, longitude: 7 deg, height: 300 m, heading: 30 deg}\n")
                .find("trajectory.start.latitude: angle 95 deg out of range [-89.9 deg, 89.9 deg]"),
            std::string::npos);
  EXPECT_NE(error(kStart + "  segments:\n    - static: 10 m\n").find("test.yaml:4: trajectory.segments[0].static"),
            std::string::npos);
  // Wrong combinations of keys.
  EXPECT_NE(error(kStart + "  segments:\n    - accelerate: {to_speed: 5 m/s}\n")
                .find("trajectory.segments[0].accelerate: accelerate needs exactly two of rate, to_speed, duration"),
            std::string::npos);
  EXPECT_NE(error(kStart + "  segments:\n    - static: 1 s\n    - static: 1 s\n    - {cruise: 1 s, static: 1 s}\n")
                .find("test.yaml:6: trajectory.segments[2]: a segment has exactly one kind; found 2"),
            std::string::npos);
  // End conditions that can never be met are found by planning, and named by line.
  const std::string never = error(kStart +
                                  "  segments:\n"
                                  "    - static: 10 s\n"
                                  "    - turn: {rate: 0 deg/s, to_heading: 90 deg}\n");
  EXPECT_NE(never.find("test.yaml:5: trajectory.segments[1]: turn: the yaw rate is zero, so the heading is never reached"),
            std::string::npos)
      << never;
  const std::string moving = error(kStart +
                                   "  segments:\n"
                                   "    - repeat:\n"
                                   "        count: 2\n"
                                   "        segments:\n"
                                   "          - accelerate: {to_speed: 5 m/s, over: 5 s}\n"
                                   "          - static: 10 s\n");
  EXPECT_NE(moving.find("test.yaml:8: trajectory.segments[0].repeat.segments[1]: static: the body is moving at 5 m/s"),
            std::string::npos)
      << moving;
  EXPECT_NE(moving.find("repetition 1 of 2"), std::string::npos);
  const std::string climb = error(kStart + "  segments:\n    - accelerate: {to_speed: 50 m/s, over: 10 s}\n"
                                           "    - climb: {rate: 5 m/s, to_height: 100 m}\n");
  EXPECT_NE(climb.find("test.yaml:5: trajectory.segments[1]: climb to 100 m from 300 m can never be met"), std::string::npos)
      << climb;
  // Beyond the scenario's duration the segments are never flown (syntax only).
  EXPECT_EQ(error(kStart + "  segments:\n    - static: 10 s\n    - turn: {rate: 0 deg/s, to_heading: 90 deg}\n", 10.0),
            "(no error)");
  // Waypoints.
  EXPECT_NE(error("trajectory:\n  start: {latitude: 45 deg, longitude: 7 deg, height: 300 m, heading: 30 deg}\n"
                  "  waypoints:\n    - {latitude: 45.01 deg, longitude: 7 deg, height: 300 m, speed: 10 m/s}\n")
                .find("test.yaml:2: trajectory.start: a waypoint path needs start.speed above zero"),
            std::string::npos);
  EXPECT_NE(error("trajectory:\n  start: {latitude: 45 deg, longitude: 7 deg, height: 300 m, heading: 30 deg, speed: 5 m/s}\n"
                  "  waypoints:\n    - {latitude: 45.01 deg, longitude: 7 deg, height: 300 m, speed: 10 m/s}\n"
                  "    - {latitude: 45.01 deg, longitude: 7 deg, height: 300 m, speed: 10 m/s}\n")
                .find("test.yaml:5: trajectory.waypoints[1]: waypoint coincides with the previous point"),
            std::string::npos);
  // Only one source of motion.
  EXPECT_NE(error(kStart + "  segments: []\n  file: x.csv\n").find("give only one of segments, waypoints, file"),
            std::string::npos);
  EXPECT_NE(error(kStart + "  file: x.csv\n").find("trajectory.start: a file profile starts at its first row"),
            std::string::npos);
}

TEST(TrajectoryConfig, CsvErrorsNameTheCsvFileAndLine) {
  const std::string dir = ::testing::TempDir();
  const std::string name = "navmc_cfg_" + std::to_string(::getpid()) + ".csv";
  const std::string path = (std::filesystem::path(dir) / name).string();
  {
    std::ofstream(path) << "0,51,0,10,0,0,0,0,0,0\n0.02,51,0,10,0,0,0,0,0,0\n0.01,51,0,10,0,0,0,0,0,0\n";
  }
  const std::string e = error("trajectory:\n  file: " + name + "\n", 0.01, dir);
  EXPECT_NE(e.find("test.yaml:2: trajectory.file: " + std::filesystem::path(path).lexically_normal().string() +
                   ":3: time 0.01 s is not after the previous row's 0.02 s"),
            std::string::npos)
      << e;
  {
    std::ofstream(path) << "0,51,0,10,0,0,0,0,0,0\n";
  }
  EXPECT_NE(error("trajectory:\n  file: " + name + "\n", 0.0, dir).find(":1: too few rows (1)"), std::string::npos);
  {
    std::ofstream(path) << "0,51,0,10,0,0,0,0,0,0\n1,51,0,10,0,0,0,0,0,0\n";
  }
  EXPECT_NE(error("trajectory:\n  file: " + name + "\n", 10.0, dir).find("the profile covers 1 s but the scenario lasts 10 s"),
            std::string::npos);
  std::filesystem::remove(path);
  EXPECT_NE(error("trajectory:\n  file: does_not_exist.csv\n", 10.0, dir).find("trajectory.file: "), std::string::npos);
}
