// The `filter:` block; see filter_config.hpp.
#include "config/filter_config.hpp"

#include <cmath>
#include <filesystem>
#include <numbers>
#include <sstream>
#include <string>

#include "config/filter_words.hpp"
#include "config/initial_errors_config.hpp"
#include "config/rates.hpp"
#include "config/sensors_config.hpp"
#include "config/vehicle_config.hpp"
#include "sim/gnss/ranging_errors.hpp"

namespace navmc::app {
namespace {

// filter.consider: [scale_factors, cross_couplings, g_sensitivity] (a list, or one word).
void parse_consider(const Node& c, nav::FilterOptions& fo) {
  fo.consider = nav::kNoTerms;
  auto add = [&](const Node& item) {
    const unsigned term = words::choose(item, words::kConsiderTerms);
    if (term & nav::estimated_terms(fo.states))
      item.fail(std::string(words::text_of(term, words::kConsiderTerms)) + " is estimated by filter.states: " +
                std::string(words::text_of(fo.states)) + "; a term is estimated or considered, not both");
    fo.consider |= term;
  };
  if (c.is_sequence()) {
    for (std::size_t i = 0; i < c.size(); ++i) add(c.at(i));
  } else if (!c.is_null()) {
    add(c);
  }
}

void parse_integration(const Node& i, const engine::Scenario& s, nav::FilterOptions& fo) {
  fo.integration = words::choose(i, words::kIntegration);
  if (fo.integration == nav::Integration::tightly_coupled) {
    if (!s.gnss.enabled || !s.gnss.uses_satellites())
      i.fail("tightly_coupled needs GNSS satellites: gnss.solution: least_squares (its constellation, "
             "visibility and ranging errors)");
    if (fo.consider != nav::kNoTerms)
      i.fail("tightly_coupled takes no filter.consider list (its clock states come after the estimated ones)");
  }
}

// filter.aiding against the rest of the scenario (the block itself: parse_aiding).
void check_aiding(const engine::FilterSpec& f, const engine::Scenario& s, const Node& aiding) {
  const engine::AidingSpec& a = f.aiding;
  for (const char* key : {"odometer", "nonholonomic", "zero_velocity", "zero_angular_rate"}) {
    const auto k = aiding.get(key);
    if (k && k->boolean() && !s.vehicle.present) k->fail("needs a vehicle: block");
  }
  if (a.odometer && !s.vehicle.odometer.enabled)
    aiding["odometer"].fail("needs vehicle.odometer (the vehicle has no odometer)");
  if (a.vehicle_states() && f.options.integration == nav::Integration::tightly_coupled)
    aiding.fail("land-vehicle aiding with tight coupling is not offered (odometer and nonholonomic need "
                "filter.integration: loosely_coupled)");
  // The aiding rate paces NHC and, with scenario detection, ZUPT / ZARU; checked only then,
  // so that the default 10 Hz does not bind a scenario that uses neither.
  const bool stationary_scenario = a.stationary_updates() && a.detection == engine::StationaryDetection::scenario;
  if (a.nonholonomic || stationary_scenario) {
    const auto r = aiding.get("rate");
    check_rate(s.imu.rate_hz, a.rate_hz, r ? *r : aiding, r ? "aiding" : "aiding (default 10 Hz)");
  }
  if (a.stationary_updates() && a.detection == engine::StationaryDetection::imu &&
      a.detector.window * s.imu.rate_hz < 2.0 - 1e-9) {
    const auto st = aiding.get("stationary");
    const auto w = st ? st->get("window") : std::nullopt;
    std::ostringstream os;
    os << "the detection window must hold at least 2 IMU samples (" << 2.0 / s.imu.rate_hz << " s at "
       << s.imu.rate_hz << " Hz)";
    (w ? *w : aiding).fail(os.str());
  }
}

// The enumerated structure keys, the aids, then the numbers that depend on them.
void parse_structure(const Node& f, const engine::Scenario& s, engine::FilterSpec& spec) {
  nav::FilterOptions& fo = spec.options;
  if (auto a = f.get("architecture")) fo.architecture = words::choose(*a, words::kArchitecture);
  if (auto st = f.get("states")) fo.states = words::choose(*st, words::kStates);
  if (auto d = f.get("discretization")) fo.discretization = words::choose(*d, words::kDiscretization);
  if (auto g = f.get("gravity_gradient")) fo.gravity_gradient = words::choose(*g, words::kGravityGradient);
  if (auto b = f.get("bias_model")) fo.bias_model = words::choose(*b, words::kBiasModel);
  if (auto c = f.get("consider")) parse_consider(*c, fo);
  if (auto i = f.get("integration")) parse_integration(*i, s, fo);
  if (auto a = f.get("aiding")) {
    spec.aiding = parse_aiding(*a);
    check_aiding(spec, s, *a);
  }
  fo.vehicle_states = spec.aiding.vehicle_states();
  if (fo.discretization == nav::Discretization::van_loan && nav::state_layout(fo).size > 33)
    f["discretization"].fail("van_loan is available up to 33 states (this filter has " +
                             std::to_string(nav::state_layout(fo).size) + "); use trapezoidal");
  if (auto c = f.get("covariance_interval")) {
    const std::int64_t k = c->integer();
    if (k < 1 || k > 1000) c->fail("covariance_interval must be between 1 and 1000 IMU steps");
    fo.covariance_interval = static_cast<int>(k);
  }
  if (auto u = f.get("use_velocity")) spec.use_velocity = u->boolean();
  if (auto g = f.get("gate")) {
    g->check_keys({"probability"});
    spec.gate_probability = (*g)["probability"].quantity_in(dims::none, 0.0, 1.0, true);
    if (!(spec.gate_probability < 1.0)) (*g)["probability"].fail("gate probability must be below 1");
  }
}

// filter.model: the filter's beliefs, against the truth's rates and sensors.
void parse_model(const Node& model, const engine::Scenario& s, engine::FilterSpec& spec) {
  model.check_keys({"imu", "gnss", "initial_errors", "vehicle"});
  spec.model_imu = parse_imu(model["imu"]);
  spec.model_gnss =
      model.get("gnss") ? parse_gnss(model["gnss"], std::filesystem::path(s.source_file).parent_path().string()) : s.gnss;
  if (const auto g = model.get("gnss"); g && spec.model_gnss.enabled && spec.model_gnss.uses_satellites()) {
    // The receiver weights each satellite by the inverse of the variance it
    // believes ((H^T W H)^-1, nav/gnss/least_squares.hpp): a zero variance
    // leaves it without a fix at every epoch.
    const sim::RangingErrorSpec& r = spec.model_gnss.ranging;
    if (!(r.range_rate_noise_sigma > 0.0))
      g->fail("a least-squares receiver weights each range rate by 1 / range_rate_noise^2: the filter's "
              "range_rate_noise must be > 0 (filter.model.gnss, or gnss when matched)");
    if (!(sim::pseudorange_variance(r, 0.5 * std::numbers::pi) > 0.0))
      g->fail("a least-squares receiver weights each pseudo-range by 1 / its variance: give the filter's model "
              "at least one of signal_in_space, ionosphere, troposphere, code_noise, multipath above 0");
  }
  spec.model_initial = parse_initial_errors(model.get("initial_errors"));
  if (!(std::abs(spec.model_imu.rate_hz - s.imu.rate_hz) <= 1e-9 * s.imu.rate_hz))
    model["imu"].fail("the filter's IMU rate must equal the IMU's rate");
  if (auto mv = model.get("vehicle")) {
    // merged over vehicle: above; alone only when the scenario has no vehicle
    if (!s.vehicle.present) mv->fail("the filter's vehicle model needs a vehicle: block (the truth's vehicle)");
    spec.model_vehicle = parse_vehicle(*mv);
    const sim::OdometerSpec& mo = spec.model_vehicle.odometer;
    if (mo.enabled && !s.vehicle.odometer.enabled)
      (*mv)["odometer"].fail("the filter's odometer model needs vehicle.odometer (the truth's odometer)");
    if (mo.enabled && !(std::abs(mo.rate_hz - s.vehicle.odometer.rate_hz) <= 1e-9 * s.vehicle.odometer.rate_hz))
      (*mv)["odometer"]["rate"].fail("the filter's odometer rate must equal vehicle.odometer.rate");
  }
}

}  // namespace

engine::FilterSpec parse_filter(const Node& f, const engine::Scenario& s) {
  f.check_keys({"architecture", "states", "discretization", "gravity_gradient", "bias_model", "consider",
                "covariance_interval", "use_velocity", "gate", "model", "integration", "aiding"});
  engine::FilterSpec spec;
  parse_structure(f, s, spec);
  parse_model(f["model"], s, spec);
  return spec;
}

}  // namespace navmc::app
