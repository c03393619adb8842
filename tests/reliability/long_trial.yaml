# tests/reliability: one trial that alone takes many seconds (1 h of a 33-state
# filter discretized by Van Loan's method at every 20 Hz IMU step
# (covariance_interval 1, set here: the default would make it 20 times faster):
# ~18 s on an idle core) with statistics epochs 2000 s apart, so an interrupt arrives inside
# the trial and far from any statistics epoch (~10 s of work away): the runner
# must still stop within a second (it checks the flag every 256 IMU steps) and
# write nothing.
name: long_trial
duration: 1 h
trials: 1
seed: 5
trajectory:
  start: {latitude: 45 deg, longitude: 7 deg, height: 300 m, heading: 30 deg}
  segments:
    - static: 60 s
imu: {rate: 20 Hz, preset: tactical}
gnss: {rate: 1 Hz, position_noise: 1.5 m, velocity_noise: 0.05 m/s}
initial_errors: {attitude: 0.05 deg, velocity: 0.1 m/s, position: 2 m}
filter: {states: cross_couplings, discretization: van_loan, covariance_interval: 1}
output: {rate: 0.0005 Hz}
