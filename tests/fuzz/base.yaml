# The valid scenario the fuzzer's first-line `key.path=value` overrides are
# applied to (like navmc check base.yaml --set key.path=value).
name: fuzz
duration: 20 s
trials: 2
trajectory:
  start: {latitude: 45 deg, longitude: 7 deg, height: 300 m, heading: 30 deg}
  segments:
    - static: 5 s
    - accelerate: {to_speed: 10 m/s, over: 5 s}
    - turn: {rate: 9 deg/s, to_heading: 120 deg}
imu: {rate: 100 Hz, preset: tactical}
gnss: {rate: 1 Hz, position_noise: 1.5 m, velocity_noise: 0.05 m/s}
initial_errors: {attitude: 0.05 deg, velocity: 0.1 m/s, position: 2 m}
