#include "engine/trial.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "engine/capacity.hpp"
#include "engine/error_groups.hpp"
#include "nav/filter/ins_gnss_filter.hpp"

namespace navmc::engine {
namespace detail {
// Defined in engine/trial_impl.hpp, instantiated once per capacity in the
// units engine/CMakeLists.txt generates.
template <int N>
void run_trial_n(const TrialContext& ctx, std::int64_t trial, analysis::TrialRecord& rec,
                 const std::atomic<bool>* stop);

bool psd_within_rounding(const double* P, int n) {
  // Storage of the largest capacity, sized at run time: no heap allocation,
  // and one instantiation of the eigensolver instead of one per capacity
  // (4.8 s of compile time each at -O3, measured 2026-12-22).
  using Bounded = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, nav::kMaxStateCapacity, nav::kMaxStateCapacity>;
  const Bounded A = Eigen::Map<const Eigen::MatrixXd>(P, n, n);
  const Eigen::SelfAdjointEigenSolver<Bounded> es(A, Eigen::EigenvaluesOnly);
  if (es.info() != Eigen::Success) return false;
  return es.eigenvalues()(0) >= -1e-9 * std::abs(es.eigenvalues()(n - 1));
}
}  // namespace detail

nav::NavState draw_initial_ins(const InitialErrorSpec& ie, const nav::NavState& truth0, const Eigen::Matrix3d& C_e_n0,
                               sim::Rng& rng) {
  auto draw = [&](const Eigen::Vector3d& value, const Eigen::Vector3d& sigma) {
    return Eigen::Vector3d(value + sigma.cwiseProduct(Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal())));
  };
  nav::NavError dx0;
  dx0.segment<3>(nav::ix::att) = C_e_n0.transpose() * draw(ie.attitude_value, ie.attitude_sigma);
  dx0.segment<3>(nav::ix::vel) = C_e_n0.transpose() * draw(ie.velocity_value, ie.velocity_sigma);
  dx0.segment<3>(nav::ix::pos) = C_e_n0.transpose() * draw(ie.position_value, ie.position_sigma);
  // remove_nav_error(x, -dx) = the state with error +dx relative to x.
  return nav::remove_nav_error(truth0, -dx0);
}

TrialContext::TrialContext(const Scenario& s, const sim::Truth& t)
    : scenario(s), truth(t), beliefs(make_beliefs(s)), layout(make_layout(s)), schedule(scenario_schedule(s)),
      sky(make_gnss_sky(s, t)),
      stationary(s.filter.aiding.stationary_updates() && s.filter.aiding.detection == StationaryDetection::scenario
                     ? sim::stationary_intervals(t)
                     : std::vector<sim::StationaryInterval>{}),
      full_nees_left_out(degenerate_states(s)) {
  const int clk = nav::state_layout(s.filter.options).clk;
  if (clk >= 0) {  // the receiver clock (trial_impl.hpp)
    full_nees_left_out.push_back(clk);
    full_nees_left_out.push_back(clk + 1);
    std::sort(full_nees_left_out.begin(), full_nees_left_out.end());
  }
}

std::vector<int> degenerate_states(const Scenario& s) {
  const nav::StateLayout L = nav::state_layout(s.filter.options);
  std::vector<int> out;
  auto zero = [](double sigma, double value) { return sigma == 0.0 && value == 0.0; };
  // Bias state of axis a: the turn-on bias, its random walk, and the bias
  // instability when the layout has no Gauss-Markov state to hold it.
  auto bias_zero = [&](const sim::SensorSpec& t, int a, bool gm_state) {
    return zero(t.bias.sigma(a), t.bias.value(a)) && t.random_walk(a) == 0.0 &&
           (gm_state || t.bias_instability.sigma(a) == 0.0);
  };
  const sim::ImuSpec &T = s.imu, &M = s.filter.model_imu;
  const std::pair<const sim::SensorSpec*, const sim::SensorSpec*> triads[2] = {{&T.accel, &M.accel},
                                                                               {&T.gyro, &M.gyro}};
  const int bias_block[2] = {nav::ix::ba, nav::ix::bg}, gm_block[2] = {L.gma, L.gmg}, sf_block[2] = {L.sa, L.sg},
            cc_block[2] = {L.ma, L.mg};
  for (int k = 0; k < 2; ++k) {
    const sim::SensorSpec &t = *triads[k].first, &m = *triads[k].second;
    for (int a = 0; a < 3; ++a) {
      if (bias_zero(t, a, gm_block[k] >= 0) && bias_zero(m, a, gm_block[k] >= 0)) out.push_back(bias_block[k] + a);
      if (gm_block[k] >= 0 && t.bias_instability.sigma(a) == 0.0 && m.bias_instability.sigma(a) == 0.0)
        out.push_back(gm_block[k] + a);
      if (sf_block[k] >= 0 && zero(t.scale_factor.sigma(a), t.scale_factor.value(a)) &&
          zero(m.scale_factor.sigma(a), m.scale_factor.value(a)))
        out.push_back(sf_block[k] + a);
    }
    for (int j = 0; cc_block[k] >= 0 && j < 6; ++j) {
      const int r = nav::offdiag_row[j], c = nav::offdiag_col[j];
      if (zero(t.cross_coupling.sigma(r, c), t.cross_coupling.value(r, c)) &&
          zero(m.cross_coupling.sigma(r, c), m.cross_coupling.value(r, c)))
        out.push_back(cc_block[k] + j);
    }
  }
  for (int j = 0; L.gg >= 0 && j < 9; ++j) {
    const sim::MatrixTerm &t = T.gyro.g_sensitivity, &m = M.gyro.g_sensitivity;
    if (zero(t.sigma(j / 3, j % 3), t.value(j / 3, j % 3)) && zero(m.sigma(j / 3, j % 3), m.value(j / 3, j % 3)))
      out.push_back(L.gg + j);
  }
  if (L.veh >= 0) {
    const sim::VehicleSpec &t = s.vehicle, &m = s.filter.model_vehicle;
    if (zero(t.odometer.scale_factor_sigma, t.odometer.scale_factor_value) &&
        zero(m.odometer.scale_factor_sigma, m.odometer.scale_factor_value))
      out.push_back(L.veh);
    for (int a = 1; a < 3; ++a)  // mounting pitch, yaw
      if (zero(t.mounting_sigma(a), t.mounting_value(a)) && zero(m.mounting_sigma(a), m.mounting_value(a)))
        out.push_back(L.veh + a);
  }
  std::sort(out.begin(), out.end());
  return out;
}

analysis::EnsembleLayout make_layout(const Scenario& s) {
  analysis::EnsembleLayout L;
  const std::int64_t steps = s.imu_steps();
  const std::int64_t every = s.steps_per_output();
  for (std::int64_t k = 0; k <= steps; k += every) L.time.push_back(static_cast<double>(k) / s.imu.rate_hz);
  const nav::StateLayout states = nav::state_layout(s.filter.options);
  for (const ErrorGroupInfo& g : kErrorGroups) {
    if (!recorded(g.group, states)) continue;
    const auto labels = axis_labels(g.axes);
    L.groups.push_back({std::string(g.name), std::string(g.unit), g.dim,
                        std::vector<std::string>(labels.begin(), labels.begin() + g.dim)});
  }
  const int n = states.size;
  // full: without the clock (trial_impl.hpp) and the degenerate states (counted)
  const int degenerate = static_cast<int>(degenerate_states(s).size());
  L.nees = {{std::string(kNeesBlockNames[0]), 3},
            {std::string(kNeesBlockNames[1]), 3},
            {std::string(kNeesBlockNames[2]), 3},
            {std::string(kNeesBlockNames[3]), (states.clk >= 0 ? n - 2 : n) - degenerate, degenerate}};
  if (s.gnss.enabled) {
    // Tight coupling: each epoch's NIS as the chi-square(2) value of equal
    // probability (trial_impl.hpp, Trial::gnss_update).
    L.nis_dof = states.clk >= 0 ? kTightNisDof : (fuses_velocity(s) ? 6 : 3);
    L.nis_capacity = static_cast<int>(steps / s.steps_per_gnss()) + 1;
  }
  // Land-vehicle aids: accepted updates per aid and statistics interval.
  if (s.filter.aiding.any())
    for (const std::string_view a : kAidNames) L.events.emplace_back(a);
  L.validate();
  return L;
}

void run_trial(const TrialContext& ctx, std::int64_t trial, analysis::TrialRecord& rec,
               const std::atomic<bool>* stop) {
  with_capacity(nav::state_layout(ctx.scenario.filter.options).size,
                [&](auto N) { detail::run_trial_n<N()>(ctx, trial, rec, stop); });
}

void run_trial(const Scenario& s, const sim::Truth& truth, std::int64_t trial, analysis::TrialRecord& rec,
               const std::atomic<bool>* stop) {
  run_trial(TrialContext(s, truth), trial, rec, stop);
}

}  // namespace navmc::engine
