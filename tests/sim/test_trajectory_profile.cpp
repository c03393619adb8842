// Groves-format CSV profiles: his example profiles load and run; a profile
// written from a generated truth and loaded back reproduces it at the rows;
// interpolation to other IMU rates; errors name file:line.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "nav/core/constants.hpp"
#include "nav/core/earth.hpp"
#include "nav/core/rotation.hpp"
#include "nav/ins/mechanization.hpp"
#include "sim/trajectory/profile.hpp"
#include "sim/trajectory/trajectory.hpp"

using namespace navmc;
using namespace navmc::sim;
using nav::Vector3d;
using nav::units::deg;

namespace {

std::size_t ix(std::int64_t k) { return static_cast<std::size_t>(k); }

std::string groves(int i) { return std::string(NAVMC_SOURCE_DIR) + "/scenarios/profiles/Profile_" + std::to_string(i) + ".csv"; }

std::string temp_path(const std::string& name) {
  return (std::filesystem::path(::testing::TempDir()) / ("navmc_traj_" + std::to_string(::getpid()) + "_" + name)).string();
}

double round_trip_position_error(const Truth& t) {
  nav::NavState s = t.state(0);
  double worst = 0.0;
  for (std::int64_t k = 0; k < t.intervals(); ++k) {
    s = nav::mechanize(s, t.increment(k), t.dt);
    worst = std::max(worst, (s.r_eb_e - t.r_eb_e[ix(k + 1)]).norm());
  }
  return worst;
}

double attitude_difference(const Truth& a, std::int64_t ka, const Truth& b, std::int64_t kb) {
  return nav::log_so3(a.C_b_e(ka) * b.C_b_e(kb).transpose()).norm();
}

Segment S(auto motion) { return Segment{motion, std::nullopt}; }

std::string load_error(const std::string& text) {
  const std::string path = temp_path("bad.csv");
  std::ofstream(path) << text;
  try {
    (void)load_profile_csv(path);
  } catch (const TrajectoryError& e) {
    std::filesystem::remove(path);
    EXPECT_EQ(e.where, "file");
    return e.message.substr(e.message.find(".csv") + 4);  // ":line: reason"
  }
  std::filesystem::remove(path);
  return "";
}

}  // namespace

TEST(TrajectoryProfile, GrovesProfilesLoadAndRun) {
  // Profile_0: 60 s (6001 rows) at rest at 51 N, 0 E, 10 m (docs/CHECK_VALUES.md: |g| = 9.81159562 m/s^2).
  // Profile_1: 60 s of car motion with two 90 deg turns; Profile_2: 175 s of car motion.
  const double spans[] = {60.0, 60.0, 175.0};
  for (int i = 0; i < 3; ++i) {
    TrajectorySpec spec;
    spec.file = groves(i);
    const Profile p = load_profile_csv(spec.file);
    EXPECT_NEAR(p.span(), spans[i], 1e-9) << i;
    EXPECT_NEAR(natural_duration(spec), spans[i], 1e-9);
    const Truth t = generate_truth(spec, 100.0, p.span());
    ASSERT_EQ(static_cast<std::size_t>(t.epochs()), p.rows.size()) << i;
    // Same rate: velocity and attitude are the rows' at every epoch.
    double dv = 0.0, datt = 0.0, dpos = 0.0;
    for (std::int64_t k = 0; k < t.epochs(); ++k) {
      const ProfileRow& row = p.rows[ix(k)];
      dv = std::max(dv, (t.v_eb_n(k) - row.v_eb_n).norm());
      datt = std::max(datt, nav::log_so3(t.C_b_n(k) * nav::euler_to_dcm(row.euler).transpose()).norm());
      // Positions are integrated from the velocities; compare with the file's.
      dpos = std::max(dpos, (t.r_eb_e[ix(k)] - nav::geodetic_to_ecef(row.position)).norm());
    }
    const double rt = round_trip_position_error(t);
    std::cout << "    Profile_" << i << ": " << t.epochs() << " epochs, max |v - v_csv| = " << dv
              << " m/s, max attitude difference = " << datt << " rad, max |r - r_csv| = " << dpos
              << " m, round trip " << rt << " m\n";
    EXPECT_LT(dv, 1e-9);
    EXPECT_LT(datt, 1e-9);
    // The file's positions carry 12 significant digits (1e-10 deg = 1.1e-5 m) and
    // Groves' own integration; ours integrates the same velocities trapezoidally
    // (measured: 0, 5.6e-6 and 1.2e-3 m).
    EXPECT_LT(dpos, 0.01);
    EXPECT_LT(rt, 1e-6);
    if (i == 0) {
      for (std::int64_t k : {std::int64_t{0}, t.epochs() - 1}) {
        EXPECT_NEAR(t.f_ib_b[ix(k)].norm(), 9.81159562, 5e-8);
        EXPECT_LT((t.w_ib_b[ix(k)] - t.C_b_e(k).transpose() * nav::omega_ie_e()).norm(), 1e-15);
      }
    }
  }
}

TEST(TrajectoryProfile, GrovesProfileInterpolatesToOtherImuRates) {
  // Profile_2 (100 Hz rows) at 400 Hz and at 50 Hz: at the shared epochs the
  // velocity and attitude are the rows' (the interpolants pass through them),
  // and the positions agree with the 100 Hz truth to the integration
  // difference of the interpolated velocity (sub-mm over 175 s; measured
  // 9e-5 m at 400 Hz, 3e-4 m at 50 Hz, where the trapezoid of the 50 Hz
  // samples differs from that of the 100 Hz rows).
  TrajectorySpec spec;
  spec.file = groves(2);
  const Truth t100 = generate_truth(spec, 100.0, 175.0);
  const Truth t400 = generate_truth(spec, 400.0, 175.0);
  const Truth t50 = generate_truth(spec, 50.0, 175.0);
  ASSERT_EQ(t400.epochs(), 70001);
  ASSERT_EQ(t50.epochs(), 8751);
  double dv = 0.0, da = 0.0, dr400 = 0.0, dr50 = 0.0;
  for (std::int64_t k = 0; k < t50.epochs(); ++k) {
    dv = std::max(dv, (t400.v_eb_e[ix(8 * k)] - t100.v_eb_e[ix(2 * k)]).norm());
    dv = std::max(dv, (t50.v_eb_e[ix(k)] - t100.v_eb_e[ix(2 * k)]).norm());
    da = std::max(da, attitude_difference(t400, 8 * k, t100, 2 * k));
    da = std::max(da, attitude_difference(t50, k, t100, 2 * k));
    dr400 = std::max(dr400, (t400.r_eb_e[ix(8 * k)] - t100.r_eb_e[ix(2 * k)]).norm());
    dr50 = std::max(dr50, (t50.r_eb_e[ix(k)] - t100.r_eb_e[ix(2 * k)]).norm());
  }
  std::cout << "    Profile_2 at 400 / 50 Hz vs 100 Hz: max |dv| = " << dv << " m/s, attitude " << da
            << " rad, |dr| = " << dr400 << " / " << dr50 << " m\n";
  EXPECT_LT(dv, 1e-6);  // ECEF velocity of the same NED velocity at slightly different positions
  EXPECT_LT(da, 1e-9);
  EXPECT_LT(dr400, 2e-3);
  EXPECT_LT(dr50, 2e-3);
  EXPECT_LT(round_trip_position_error(t400), 1e-6);
  EXPECT_LT(round_trip_position_error(t50), 1e-6);
}

TEST(TrajectoryProfile, WrittenProfileLoadsBackAndReproducesTheTruthAtTheRows) {
  // A car-like motion with turns, climbs and rolls, written in Groves' format
  // and read back at the same rate: the loaded truth is the generated one.
  TrajectorySpec spec;
  spec.start = {.latitude = 51 * deg, .longitude = -1 * deg, .height = 80.0, .heading = 20 * deg, .speed = 12.0};
  spec.segments = {S(seg::Turn{.rate = 10 * deg, .angle = 120 * deg}), S(seg::VerticalChange{.rate = 1.0, .by = 5.0}),
                   S(seg::SpeedChange{.rate = 1.5, .to_speed = 20.0}),
                   S(seg::Rotation{.axis = seg::Rotation::Axis::roll, .rate = 30 * deg, .angle = 20 * deg}),
                   S(seg::Turn{.rate = -8 * deg, .angle = -90 * deg})};
  const double T = 60.0;
  const Truth original = generate_truth(spec, 100.0, T);
  const std::string path = temp_path("written.csv");
  write_profile_csv(original, path);
  TrajectorySpec from_file;
  from_file.file = path;
  const Truth loaded = generate_truth(from_file, 100.0, T);
  ASSERT_EQ(loaded.epochs(), original.epochs());
  double dr = 0.0, dv = 0.0, da = 0.0;
  for (std::int64_t k = 0; k < loaded.epochs(); ++k) {
    dr = std::max(dr, (loaded.r_eb_e[ix(k)] - original.r_eb_e[ix(k)]).norm());
    dv = std::max(dv, (loaded.v_eb_e[ix(k)] - original.v_eb_e[ix(k)]).norm());
    da = std::max(da, attitude_difference(loaded, k, original, k));
  }
  std::cout << "    same rate: max |dr| = " << dr << " m, |dv| = " << dv << " m/s, attitude " << da << " rad\n";
  // Shortest round-trip decimals: only the deg <-> rad conversions round (1e-16 relative).
  EXPECT_LT(dr, 1e-6);
  EXPECT_LT(dv, 1e-12);
  EXPECT_LT(da, 1e-13);

  // Every 10th row (10 Hz) loaded at 100 Hz: at the rows, velocity and attitude
  // are reproduced; positions drift by the integral of the interpolation
  // error of the velocity between rows (cubic spline, error ~ h^4 |v''''|/384).
  write_profile_csv(original, path, 10);
  const Truth coarse = generate_truth(from_file, 100.0, T);
  double dv10 = 0.0, da10 = 0.0, dr10 = 0.0;
  for (std::int64_t k = 0; k < coarse.epochs(); k += 10) {
    dv10 = std::max(dv10, (coarse.v_eb_n(k) - original.v_eb_n(k)).norm());
    da10 = std::max(da10, nav::log_so3(coarse.C_b_n(k) * original.C_b_n(k).transpose()).norm());
    dr10 = std::max(dr10, (coarse.r_eb_e[ix(k)] - original.r_eb_e[ix(k)]).norm());
  }
  std::cout << "    10 Hz rows at 100 Hz: at the rows max |dv| = " << dv10 << " m/s, attitude " << da10
            << " rad, |dr| = " << dr10 << " m\n";
  EXPECT_LT(dv10, 1e-9);
  EXPECT_LT(da10, 1e-12);
  EXPECT_LT(dr10, 1e-3);  // measured 1.3e-5 m
  std::filesystem::remove(path);
}

TEST(TrajectoryProfile, ErrorsNameFileAndLine) {
  EXPECT_EQ(load_error("0,51,0,10,0,0,0,0,0,0\n0.01,51,0,10,0,0,0,0,0,0\n0.01,51,0,10,0,0,0,0,0,0\n"),
            ":3: time 0.01 s is not after the previous row's 0.01 s (rows must be in strictly increasing time order)");
  EXPECT_EQ(load_error("0,51,0,10,0,0,0,0,0,0\n"), ":1: too few rows (1); a profile needs at least 2");
  EXPECT_EQ(load_error(""), ": too few rows (0); a profile needs at least 2");
  EXPECT_NE(load_error("0,51,0,10,0,0,0,0,0,0\n\n0.01,51,0,10,0,0,0,0,0\n").find(":3: expected 10 comma-separated values"),
            std::string::npos);
  EXPECT_EQ(load_error("0,51,0,10,0,0,0,0,0,0\n0.01,51,x,10,0,0,0,0,0,0\n"), ":2: value 3 'x' is not a finite number");
  EXPECT_EQ(load_error("0,91,0,10,0,0,0,0,0,0\n0.01,51,0,10,0,0,0,0,0,0\n"), ":1: latitude 91 deg is outside [-90, 90] deg");
  try {
    (void)load_profile_csv("/nonexistent/profile.csv");
    FAIL();
  } catch (const TrajectoryError& e) {
    EXPECT_EQ(std::string(e.what()), "file: /nonexistent/profile.csv: cannot open the profile file");
  }
  // A scenario longer than the file.
  TrajectorySpec spec;
  spec.file = groves(1);
  try {
    (void)generate_truth(spec, 100.0, 61.0);
    FAIL();
  } catch (const TrajectoryError& e) {
    EXPECT_NE(std::string(e.what()).find("the profile covers 60 s but the scenario lasts 61 s"), std::string::npos) << e.what();
  }
}
