# matched_car.yaml (15 matched states, 1 Hz GNSS, 10 min, with a 60 s
# outage here) on a land vehicle with every aid (issue 20 tests,
# tests/engine/test_land_vehicle.cpp): odometer, non-holonomic constraint,
# ZUPT and ZARU in the static segments, a mounting error the filter
# estimates (pitch, yaw; no roll, which it has no state for), all beliefs
# matched: 18 states.
include: matched_car.yaml
name: aided-car
trials: 100
trajectory:
  start: {latitude: 45 deg, longitude: 7 deg, height: 300 m, heading: 30 deg}
  segments:
    - static: 30 s
    - accelerate: {to_speed: 15 m/s, over: 10 s}
    - repeat:
        count: 4
        segments:
          - cruise: 30 s
          - turn: {rate: 9 deg/s, to_heading: 210 deg}
          - cruise: 30 s
          - turn: {rate: -9 deg/s, to_heading: 30 deg}
    - decelerate: {to_speed: 0 m/s, over: 8 s}
    - static: 30 s
gnss:
  outages:
    - {start: 250 s, duration: 60 s}
vehicle:
  mounting: {sigma: [0 deg, 0.5 deg, 0.5 deg]}   # roll: not estimated (unobservable), so none here (docs/LAND_VEHICLE.md)
  constraint_noise: {lateral: 0.05 m/s, vertical: 0.03 m/s}
  stationary_noise: {velocity: 0.005 m/s, angular_rate: 0.001 deg/s}
  odometer:
    rate: 10 Hz
    lever_arm: [-1.4 m, 0.75 m, 0.4 m]
    scale_factor: {sigma: 0.3 %}
    noise: 0.02 m/s
    quantization: 0.001 m   # 1 mm pulses (1 cm at 10 Hz: measured underconfident, docs/LAND_VEHICLE.md)
filter:
  aiding: {odometer: true, nonholonomic: true, zero_velocity: true, zero_angular_rate: true, rate: 10 Hz}
