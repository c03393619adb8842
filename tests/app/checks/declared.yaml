# matched.yaml with a `checks:` block of every kind: evaluated after the run
# without --check (tests/app/check_gate.sh expects exit 0). The bounds follow
# from the scenario, not from a previous run:
#  * nees/nis shares: the issue's 95% intervals, 85% of the epochs (as the default gate);
#  * horizontal position RMS after the first minute below 1.5 m: a filter that
#    combines many fixes must do better than one fix, whose horizontal RMS is
#    sqrt(2) x 1 m = 1.41 m;
#  * RMS / sigma in [0.5, 1.5] at every epoch: for 50 trials the ratio of a
#    consistent filter is sqrt(chi2(50)/50) per component, outside [0.5, 1.5]
#    with probability about 1e-6 per epoch (4.7 sigma above, 5.5 below).
include: matched.yaml
name: checks-declared
checks:
  - {nees: position, inside_share: 85%}
  - {nees: attitude, inside_share: 0.85, name: nees attitude (declared)}
  - {nis: true, inside_share: 0.85}
  - {mean_nis: inside}
  - {rms: position_ned, axis: horizontal, below: 1.5 m, window: {start: 60 s}}
  - {rms_over_sigma: position_ned, within: [0.5, 1.5]}
  - {rms_over_sigma: attitude_ned, axis: D, within: [0.5, 1.5], window: {start: 30 s, end: 8 min}}
