# An aircraft with a navigation-grade IMU: climb, 30 deg banked turns, an
# aileron roll, descent; 1 Hz GNSS with a 2-minute outage during the turns.
name: aircraft
duration: 10 min
trials: 100
seed: 7
trajectory:
  start: {latitude: 51 deg, longitude: -1 deg, height: 1000 m, heading: 270 deg, speed: 120 m/s}
  transition: 3 s
  segments:
    - cruise: 60 s
    - climb: {rate: 10 m/s, by: 600 m}
    - cruise: 30 s
    - turn: {bank: 30 deg, angle: 180 deg}
    - cruise: 30 s
    - turn: {bank: -30 deg, angle: -180 deg}
    - roll: {rate: 60 deg/s, angle: 360 deg}
    - descend: {rate: 8 m/s, by: 600 m}
    - cruise: 60 s
imu:
  rate: 200 Hz
  preset: navigation
gnss:
  rate: 1 Hz
  position_noise: [1 m, 1 m, 2 m]
  velocity_noise: 0.03 m/s
  lever_arm: [2 m, 0 m, -1 m]
  outages:
    - {start: 200 s, duration: 120 s}
initial_errors:
  attitude: [0.01 deg, 0.01 deg, 0.05 deg]
  velocity: 0.05 m/s
  position: 1 m
filter: {architecture: closed_loop, states: biases}
output: {rate: 1 Hz}
