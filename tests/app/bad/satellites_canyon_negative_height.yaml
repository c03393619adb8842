# expect: gnss.urban_canyon.building_height
name: bad
duration: 120 s
trials: 4
seed: 1
trajectory:
  start: {latitude: 45 deg, longitude: 7 deg, height: 300 m, heading: 30 deg}
imu:
  rate: 100 Hz
  preset: tactical
gnss:
  rate: 1 Hz
  solution: least_squares
  urban_canyon: {street_width: 20 m, building_height: -3 m}
initial_errors:
  attitude: 0.1 deg
  velocity: 0.1 m/s
  position: 2 m
filter:
  architecture: closed_loop
  states: biases
output: {rate: 1 Hz}
