#include "engine/step_loop.hpp"

namespace navmc::engine {

Schedule scenario_schedule(const Scenario& s) {
  Schedule sc;
  sc.dt = 1.0 / s.imu.rate_hz;
  sc.steps = s.imu_steps();
  sc.output_every = s.steps_per_output();
  sc.epochs = static_cast<int>(sc.steps / sc.output_every) + 1;  // make_layout's epochs
  if (s.gnss.enabled) {
    sc.gnss_every = s.steps_per_gnss();
    sc.outages = &s.gnss;
  }
  // Land-vehicle aids: the odometer at its rate, NHC (and ZUPT / ZARU with
  // scenario detection) at the aiding rate, from the first interval on.
  const AidingSpec& aid = s.filter.aiding;
  if (aid.odometer) sc.odometer_every = s.steps_per_odometer();
  if (aid.nonholonomic || (aid.stationary_updates() && aid.detection == StationaryDetection::scenario))
    sc.aiding_every = s.steps_per_aiding();
  return sc;
}

}  // namespace navmc::engine
