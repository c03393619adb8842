// The land vehicle of a scenario (issue 20): how the IMU sits in it, how well
// it obeys its motion constraints, and its odometer.
//
// Frames. The vehicle frame v has x forward, y right, z down; the IMU body b
// is rotated from it by the mounting angles (roll, pitch, yaw of the body in
// the vehicle frame): C_b_v = nav::euler_to_dcm(mounting) (nav/aiding/
// land_vehicle.hpp, mounting_dcm). The truth trajectory moves the IMU body
// with its velocity along body x, so the true vehicle frame of a trial with
// a non-zero mounting error sees lateral and vertical velocities of about
// -yaw v and +pitch v: the constraints are violated exactly as they are by a
// misaligned IMU in a real car, and the filter's mount states see it.
//
// Measurements the truth gives the filter (nav/aiding/land_vehicle.hpp):
//  - odometer speed at its rate: (1 + s) u_x + w, u = the wheel's velocity in
//    the true vehicle frame, nav::wheel_velocity_v(truth, w_ib_b, l_bw_b,
//    C_b_v), s the trial's scale-factor error, w white noise; with a
//    quantization q, the odometer counts whole pulses of distance q over each
//    interval T and reports pulses q / T, carrying the remainder (so the
//    distance error never exceeds q);
//  - non-holonomic constraint: the lateral and vertical wheel velocity
//    u_y, u_z of the true vehicle frame plus white noise (slip, suspension:
//    constraint_noise), what a real car's "0, 0" is to its truth;
//  - zero velocity / zero angular rate while the truth is stationary: white
//    noise of stationary_noise around 0.
// Random draws: stream::vehicle with sub-streams vehicle_sub (turn_on:
// mounting and scale factor per trial; odometer: its white noise;
// constraint: NHC noise; stationary: ZUPT and ZARU noise), so switching one
// term never shifts the others.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "sim/random/rng.hpp"
#include "sim/trajectory/truth.hpp"

namespace navmc::sim {

/// The vehicle's odometer (wheel-speed or distance-increment sensor).
struct OdometerSpec {
  bool enabled = false;                     // the vehicle has an odometer
  double rate_hz = 10.0;                    // output rate [Hz]; must divide the IMU rate
  Vector3d lever_arm_b = Vector3d::Zero();  // l_bw_b, IMU to the wheel's contact point, body axes [m]
  double scale_factor_sigma = 0.0;          // per-trial scale-factor error s = value + sigma n [-]
  double scale_factor_value = 0.0;          // [-]
  double noise = 0.0;                       // white speed noise, 1-sigma per output [m/s]
  double quantization = 0.0;                // distance per pulse [m]; 0 = none
};

/// The vehicle (scenario key `vehicle:`). SI.
struct VehicleSpec {
  bool present = false;                        // the scenario has a `vehicle:` block
  Vector3d mounting_sigma = Vector3d::Zero();  // roll, pitch, yaw of the IMU body in the vehicle frame, 1-sigma [rad]
  Vector3d mounting_value = Vector3d::Zero();  // fixed part [rad]; a trial draws value + sigma .* n
  double lateral_noise = 0.0;                  // NHC: lateral wheel velocity (slip), white 1-sigma per update [m/s]
  double vertical_noise = 0.0;                 // NHC: vertical wheel velocity (suspension) [m/s]
  double zero_velocity_noise = 0.0;            // ZUPT: velocity at standstill (vibration), 1-sigma per axis [m/s]
  double zero_rate_noise = 0.0;                // ZARU: angular rate at standstill, 1-sigma per axis [rad/s]
  OdometerSpec odometer;
};

/// Sub-streams of stream::vehicle.
namespace vehicle_sub {
inline constexpr std::uint32_t turn_on = 1;     // mounting angles (3 normals), then odometer scale factor (1)
inline constexpr std::uint32_t odometer = 2;    // odometer white noise (1 normal per output)
inline constexpr std::uint32_t constraint = 3;  // NHC noise (2 normals per update: lateral, vertical)
inline constexpr std::uint32_t stationary = 4;  // ZUPT (3 normals per update), then ZARU (3 normals per update)
}  // namespace vehicle_sub

/// A trial's vehicle errors.
struct VehicleErrors {
  Vector3d mounting = Vector3d::Zero();  // roll, pitch, yaw of the body in the vehicle frame [rad]
  Matrix3d C_b_v = Matrix3d::Identity(); // body to vehicle, mounting_dcm(mounting)
  double odometer_scale_factor = 0.0;    // s [-]
};

/// The trial's mounting angles and odometer scale factor: value + sigma n,
/// drawn from `rng` in the order of vehicle_sub::turn_on (3 mounting normals
/// always, then 1 scale-factor normal always, so that a zero sigma does not
/// shift later draws).
VehicleErrors draw_vehicle_errors(const VehicleSpec& spec, Rng& rng);

/// The odometer of one trial: measure() at each output epoch.
class Odometer {
 public:
  /// rng: the trial's stream::vehicle stream (the odometer takes its sub-stream).
  Odometer(const OdometerSpec& spec, double scale_factor, const Rng& vehicle_stream);
  /// The speed reported for an output interval T [s] > 0 whose true forward
  /// wheel speed (vehicle frame) at the epoch is u_x [m/s]: (1 + s) u_x + w,
  /// then quantized as pulses of distance q over T with the remainder carried.
  double measure(double u_x, double T);

 private:
  OdometerSpec spec_;
  double scale_factor_;
  Rng rng_;
  double carried_ = 0.0;  // distance counted by the wheel but not yet reported as a whole pulse [m]
};

/// A stationary period of the truth [start, end] [s].
struct StationaryInterval {
  double start = 0.0;
  double end = 0.0;
};

/// The stationary periods of a truth: maximal runs of epochs at which the
/// body is at rest relative to the Earth (|v_eb_e| <= speed_tolerance and
/// |w_eb_b| = |w_ib_b - C_e_b w_ie_e| <= rate_tolerance), of at least two
/// epochs. What the scenario tells a ZUPT with known static segments.
std::vector<StationaryInterval> stationary_intervals(const Truth& truth, double speed_tolerance = 1e-9,
                                                     double rate_tolerance = 1e-12);

/// Whether the truth is stationary at t, over intervals in time order, for
/// times that only move forward (a cursor: O(1) per query, amortized).
class StationaryCursor {
 public:
  explicit StationaryCursor(const std::vector<StationaryInterval>& intervals) : intervals_(&intervals) {}
  bool at(double t) {
    const std::vector<StationaryInterval>& v = *intervals_;
    while (next_ < v.size() && v[next_].end < t - 1e-9) ++next_;  // past intervals that ended before t
    return next_ < v.size() && v[next_].start <= t + 1e-9;
  }

 private:
  const std::vector<StationaryInterval>* intervals_;
  std::size_t next_ = 0;
};

}  // namespace navmc::sim
