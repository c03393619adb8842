# The default car (scenarios/default.yaml: tactical IMU, 1 Hz GNSS, one 60 s
# outage at 300 s, the 48-state filter) with land-vehicle aiding
# (docs/LAND_VEHICLE.md): a 10 Hz odometer on the rear wheel with a 0.3 %
# scale-factor error, the non-holonomic constraint with 5 cm/s of slip and
# 3 cm/s of suspension motion, an IMU mounted to within 0.5 deg of the
# vehicle's axes, and zero-velocity / zero-angular-rate updates in the
# known static segments (60 s at the start, 30 s at the end). The filter adds
# the 3 vehicle states (odometer scale factor, mounting pitch and yaw): 51
# states. Its beliefs are matched (filter.model.vehicle defaults to vehicle),
# the ZARU R with the gyro's quantization (docs/LAND_VEHICLE.md). It passes
# its gate (navmc run scenarios/car-odometer.yaml --check) with 300 trials,
# seeds 1-3; with 100 the position ANEES has about 4 independent epochs and
# a consistent filter fails the 85% share often.
#
# The sweep: odometer scale-factor sigma x outage length (navmc sweep
# scenarios/car-odometer.yaml); `--set filter.aiding.odometer=false` etc.
# turn single aids off.
include: default.yaml
name: car-odometer
trials: 300

vehicle:
  mounting: {sigma: [0.2 deg, 0.5 deg, 0.5 deg]}     # roll, pitch, yaw of the IMU in the vehicle frame
  constraint_noise: {lateral: 0.05 m/s, vertical: 0.03 m/s}
  stationary_noise: {velocity: 0.005 m/s, angular_rate: 0.001 deg/s}
  odometer:
    rate: 10 Hz
    lever_arm: [-1.4 m, 0.75 m, 0.4 m]   # body axes, IMU to the rear-left wheel's contact point
    scale_factor: {sigma: 0.3 %}
    noise: 0.02 m/s
    quantization: 0.002 m                # distance per pulse (a 1 cm pulse at 10 Hz: docs/LAND_VEHICLE.md)

filter:
  aiding:
    odometer: true
    nonholonomic: true
    zero_velocity: true
    zero_angular_rate: true
    rate: 10 Hz
    stationary: {detection: scenario}

sweep:
  vary:
    vehicle.odometer.scale_factor.sigma: [0.1 %, 0.3 %, 1 %]
    gnss.outages[0].duration: [30 s, 60 s, 120 s]
