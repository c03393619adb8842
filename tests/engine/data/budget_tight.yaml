# Covariance analysis against Monte Carlo, tight coupling (issue 30): the car
# and sky of budget_ls.yaml (tactical IMU, a 40 s outage, satellites setting
# and rising behind the street's walls at each turn) with a tightly coupled
# filter: every pseudo-range and range rate a scalar row, the receiver clock
# two filter states. Every per-satellite term is on in the truth (signal in
# space, ionosphere, troposphere, Gauss-Markov multipath, code and range-rate
# noise), and the filter takes each for white noise, so it is mismatched;
# the clock is matched (its noise and initial sigma as the truth's).
name: budget-tight
include: budget_ls.yaml
filter:
  states: biases
  bias_model: gauss_markov
  discretization: trapezoidal
  integration: tightly_coupled
