// Round trip: the error-free increments of a truth, fed to nav::mechanize from
// the true initial state, reproduce the truth (issue: < 1 mm and < 1e-9 rad
// after 1 hour at 100 Hz). This is the defining property of the increments:
// a trial without sensor errors navigates exactly, so every navigation error
// a trial shows comes from the sensor errors it injected.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <iostream>

#include "nav/core/constants.hpp"
#include "nav/core/rotation.hpp"
#include "nav/ins/mechanization.hpp"
#include "sim/trajectory/trajectory.hpp"

using namespace navmc;
using namespace navmc::sim;
using nav::units::deg;

namespace {

struct RoundTrip {
  double max_position = 0.0;  // [m]
  double max_velocity = 0.0;  // [m/s]
  double max_attitude = 0.0;  // [rad]
  double end_position = 0.0, end_attitude = 0.0;
};

RoundTrip round_trip(const Truth& truth) {
  RoundTrip e;
  nav::NavState s = truth.state(0);
  for (std::int64_t k = 0; k < truth.intervals(); ++k) {
    s = nav::mechanize(s, truth.increment(k), truth.dt);
    const nav::NavState t = truth.state(k + 1);
    const double dr = (s.r_eb_e - t.r_eb_e).norm();
    const double dv = (s.v_eb_e - t.v_eb_e).norm();
    const double da = nav::log_so3(s.C_b_e * t.C_b_e.transpose()).norm();
    e.max_position = std::max(e.max_position, dr);
    e.max_velocity = std::max(e.max_velocity, dv);
    e.max_attitude = std::max(e.max_attitude, da);
    e.end_position = dr;
    e.end_attitude = da;
  }
  std::cout << "    round trip over " << truth.duration() << " s: max |dr| = " << e.max_position
            << " m, max |dv| = " << e.max_velocity << " m/s, max attitude = " << e.max_attitude << " rad\n";
  return e;
}

Segment S(auto motion) { return Segment{motion, std::nullopt}; }

}  // namespace

TEST(TrajectoryRoundTrip, StationaryAt45DegForAnHour) {
  TrajectorySpec spec;
  spec.start = {.latitude = 45 * deg, .longitude = 7 * deg, .height = 300.0, .heading = 30 * deg,
                .pitch = 2 * deg, .roll = -1 * deg};
  const Truth truth = generate_truth(spec, 100.0, 3600.0);
  ASSERT_EQ(truth.epochs(), 360001);
  const RoundTrip e = round_trip(truth);
  EXPECT_LT(e.max_position, 1e-3);
  EXPECT_LT(e.max_attitude, 1e-9);
}

TEST(TrajectoryRoundTrip, CarFigureEightRepeatedForAnHour) {
  // A figure eight: two 270 deg loops of opposite sense joined by straight
  // legs that cross (radius 15 m/s / 9 deg/s = 95.5 m), driven for an hour.
  TrajectorySpec spec;
  spec.start = {.latitude = 45 * deg, .longitude = 7 * deg, .height = 300.0, .heading = 45 * deg};
  seg::Repeat loop;
  loop.count = 100;
  loop.segments = {S(seg::Cruise{.duration = 6.4}), S(seg::Turn{.rate = 9 * deg, .angle = 270 * deg}),
                   S(seg::Cruise{.duration = 12.8}), S(seg::Turn{.rate = -9 * deg, .angle = -270 * deg}),
                   S(seg::Cruise{.duration = 6.4})};
  spec.segments = {S(seg::Static{.duration = 60.0}), S(seg::SpeedChange{.to_speed = 15.0, .duration = 10.0}),
                   S(loop)};
  ASSERT_GT(natural_duration(spec), 3600.0);
  const Truth truth = generate_truth(spec, 100.0, 3600.0);
  const RoundTrip e = round_trip(truth);
  EXPECT_LT(e.max_position, 1e-3);
  EXPECT_LT(e.max_attitude, 1e-9);
}

TEST(TrajectoryRoundTrip, AircraftTenMinutesWithBankedTurnsClimbsAndA60DegPerSecondRoll) {
  TrajectorySpec spec;
  spec.start = {.latitude = 45 * deg, .longitude = 7 * deg, .height = 1000.0, .heading = 0.0, .speed = 100.0};
  spec.transition = 2.0;
  seg::Repeat pattern;
  pattern.count = 3;
  pattern.segments = {
      S(seg::Cruise{.duration = 20.0}),
      S(seg::Turn{.bank = 30 * deg, .to_heading = 90 * deg}),
      S(seg::VerticalChange{.rate = 10.0, .to_height = 1500.0}),
      S(seg::Rotation{.axis = seg::Rotation::Axis::roll, .rate = 60 * deg, .angle = 360 * deg}),
      S(seg::Turn{.bank = -30 * deg, .angle = -180 * deg}),
      S(seg::VerticalChange{.descend = true, .pitch = 3 * deg, .to_height = 1000.0}),
      S(seg::Rotation{.axis = seg::Rotation::Axis::pitch, .rate = 5 * deg, .angle = 10 * deg}),
      S(seg::Rotation{.axis = seg::Rotation::Axis::pitch, .rate = -5 * deg, .angle = -10 * deg}),
      S(seg::SpeedChange{.rate = 2.0, .to_speed = 150.0}),
      S(seg::Turn{.bank = 30 * deg, .to_heading = 0.0}),
      S(seg::SpeedChange{.decelerate = true, .rate = 2.0, .to_speed = 100.0}),
  };
  spec.segments = {S(pattern)};
  ASSERT_GT(natural_duration(spec), 600.0);
  const Truth truth = generate_truth(spec, 100.0, 600.0);
  const RoundTrip e = round_trip(truth);
  EXPECT_LT(e.max_position, 1e-3);
  EXPECT_LT(e.max_attitude, 1e-9);
}
