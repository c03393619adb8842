# A malformed checks: block: the RMS limit of a position has the unit of an
# angle. Load-time error, exit 2, naming this file:line and checks[1].below.
include: matched.yaml
name: checks-bad
checks:
  - {nees: position, inside_share: 0.9}
  - {rms: position_ned, below: 5 deg}
