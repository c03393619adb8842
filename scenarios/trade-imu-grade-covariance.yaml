# The covariance twin of scenarios/trade-imu-grade.yaml: the same car, GNSS,
# outage, filter and IMU grades, each point evaluated by one covariance
# analysis (navmc budget) instead of Monte-Carlo trials. The table adds the
# dominant error source of each point. docs/COVARIANCE.md compares
# both methods on these points (time and largest difference).
#
#   navmc sweep scenarios/trade-imu-grade-covariance.yaml
include: trade-imu-grade.yaml
name: trade-imu-grade-covariance
sweep:
  method: covariance
