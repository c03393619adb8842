# Stationary free-inertial run (no GNSS) with a navigation-grade IMU: the
# horizontal position error shows the Schuler oscillation (period 84.4 min),
# and the vertical channel diverges (time constant ~9.5 min) as theory says.
name: free-inertial
duration: 90 min
trials: 50
seed: 3
trajectory:
  start: {latitude: 45 deg, longitude: 7 deg, height: 100 m, heading: 0 deg}
imu:
  rate: 100 Hz
  preset: navigation
gnss: {enabled: false}
initial_errors:
  attitude: [0.001 deg, 0.001 deg, 0.01 deg]
  velocity: 0.001 m/s
  position: 0.1 m
filter: {states: biases}
output: {rate: 0.1 Hz}
