#include "engine/trial.hpp"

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
                     : std::vector<sim::StationaryInterval>{}) {}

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
  L.nees = {{std::string(kNeesBlockNames[0]), 3},
            {std::string(kNeesBlockNames[1]), 3},
            {std::string(kNeesBlockNames[2]), 3},
            {std::string(kNeesBlockNames[3]), states.clk >= 0 ? n - 2 : n}};  // full: without the clock (trial_impl.hpp)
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
