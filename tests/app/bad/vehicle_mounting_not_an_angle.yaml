# expect: vehicle.mounting.sigma
# mounting angles take angle units
name: bad
duration: 120 s
trials: 4
seed: 1
trajectory:
  start: {latitude: 45 deg, longitude: 7 deg, height: 300 m, heading: 30 deg, speed: 10 m/s}
imu:
  rate: 100 Hz
  preset: tactical
gnss:
  rate: 1 Hz
  position_noise: 2 m
  velocity_noise: 0.1 m/s
initial_errors:
  attitude: 0.1 deg
  velocity: 0.1 m/s
  position: 2 m
vehicle:
  mounting: {sigma: [0.1 m, 0.5 deg, 0.5 deg]}
  constraint_noise: {lateral: 0.1 m/s, vertical: 0.05 m/s}
  odometer: {rate: 10 Hz, scale_factor: {sigma: 0.5 %}, noise: 0.02 m/s}
