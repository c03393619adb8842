#include "engine/replay.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>

#include "engine/beliefs.hpp"
#include "engine/error_groups.hpp"
#include "engine/gnss_update.hpp"
#include "engine/trial.hpp"
#include "nav/core/earth.hpp"
#include "nav/filter/ins_gnss_filter.hpp"
#include "sim/gnss/gnss_model.hpp"
#include "sim/imu/imu_model.hpp"
#include "sim/random/rng.hpp"

namespace navmc::engine {

using Eigen::Matrix3d;
using Eigen::Vector3d;

RecordedData trial_data(const Scenario& s, const sim::Truth& truth, std::int64_t trial) {
  if (s.gnss.enabled && s.gnss.uses_satellites())
    throw std::invalid_argument("gnss.solution: least_squares cannot be exported yet (only gnss.solution: fix)");
  if (s.filter.aiding.any())
    throw std::invalid_argument("filter.aiding: land-vehicle aiding cannot be exported yet");
  const auto t = static_cast<std::uint64_t>(trial);
  // The trial's streams (engine/trial_impl.hpp, Trial's constructor), read in its order.
  sim::Rng rng_init(s.seed, t, sim::stream::initial_errors), rng_const(s.seed, t, sim::stream::imu_turn_on),
      rng_run(s.seed, t, sim::stream::imu_in_run), rng_gnss(s.seed, t, sim::stream::gnss_noise);
  const double dt = 1.0 / s.imu.rate_hz;
  sim::ImuSensor imu(s.imu, sim::draw_imu_errors(s.imu, rng_const), dt, rng_run);
  sim::GnssReceiver gnss(s.gnss, rng_gnss);
  RecordedData d;
  d.dt = dt;
  const nav::NavState truth0 = truth.state(0);
  const nav::Geodetic g0 = nav::ecef_to_geodetic(truth0.r_eb_e);
  d.initial = draw_initial_ins(s.initial_errors, truth0, nav::C_e_n(g0.latitude, g0.longitude), rng_init);
  const Vector3d pos_sigma =
      (s.gnss.position_noise.cwiseAbs2() + s.gnss.correlated_position_error.sigma.cwiseAbs2()).cwiseSqrt();
  const std::int64_t steps = s.imu_steps();
  const std::int64_t gnss_every = s.gnss.enabled ? s.steps_per_gnss() : 0;
  d.imu.reserve(static_cast<std::size_t>(steps));
  d.truth_time.emplace();
  d.truth.emplace();
  for (std::int64_t k = 0; k <= steps; ++k) {
    const double tk = static_cast<double>(k) * dt;
    d.truth_time->push_back(tk);
    d.truth->push_back(truth.state(k));
    if (gnss_every > 0 && k > 0 && k % gnss_every == 0 && !s.gnss.in_outage(tk)) {
      const sim::GnssFix f = gnss.measure(tk, truth.state(k), truth.w_ib_b[static_cast<std::size_t>(k)]);
      RecordedFix r;
      r.time = tk;
      r.r_ea_e = f.r_ea_e;
      r.v_ea_e = f.v_ea_e;
      r.has_velocity = f.has_velocity;
      r.position_sigma_ned = pos_sigma;
      r.velocity_sigma_ned = s.gnss.velocity_noise;
      d.gnss.push_back(r);
    }
    if (k == steps) break;
    d.imu.push_back(imu.measure(truth.increment(k)));
  }
  return d;
}

namespace {

std::int64_t steps_per_output(const Scenario& s, double dt) {
  return std::max<std::int64_t>(1, std::llround(1.0 / (dt * s.output.rate_hz)));
}

}  // namespace

analysis::EnsembleLayout replay_layout(const Scenario& s, const RecordedData& d) {
  analysis::EnsembleLayout L;
  const auto steps = static_cast<std::int64_t>(d.imu.size());
  const std::int64_t every = steps_per_output(s, d.dt);
  for (std::int64_t k = 0; k <= steps; k += every) L.time.push_back(d.t0 + static_cast<double>(k) * d.dt);
  for (const ErrorGroup g : {ErrorGroup::position_ned, ErrorGroup::velocity_ned, ErrorGroup::attitude_ned}) {
    const ErrorGroupInfo& i = info(g);
    const auto labels = axis_labels(i.axes);
    L.groups.push_back({std::string(i.name), std::string(i.unit), i.dim,
                        std::vector<std::string>(labels.begin(), labels.begin() + i.dim)});
  }
  for (int b = 0; b < 3; ++b) L.nees.push_back({std::string(kNeesBlockNames[static_cast<std::size_t>(b)]), 3});
  if (!d.gnss.empty()) {
    L.nis_dof = fuses_velocity(s) && d.gnss.front().has_velocity ? 6 : 3;
    L.nis_capacity = static_cast<int>(d.gnss.size());
  }
  L.validate();
  return L;
}

namespace {

template <int N>
ReplayResult replay_n(const Scenario& s, const RecordedData& d, const std::atomic<bool>* stop) {
  ReplayResult out;
  out.layout = replay_layout(s, d);
  out.record.resize(out.layout);
  analysis::TrialRecord& rec = out.record;
  rec.trial = 0;
  const FilterBeliefs beliefs = make_beliefs(s);
  const nav::StateLayout L = nav::state_layout(beliefs.config);
  // P0's NED frame: at the truth's first position when there is a truth (as a
  // trial resolves it at the true initial position), else at the initial state.
  const nav::Geodetic g0 =
      nav::ecef_to_geodetic(d.truth && !d.truth->empty() ? d.truth->front().r_eb_e : d.initial.r_eb_e);
  nav::InsGnssFilter<N> filter(beliefs.config, d.initial,
                               initial_covariance<N>(beliefs.prior, nav::C_e_n(g0.latitude, g0.longitude), L),
                               nav::ImuErrorEstimate{});
  const auto steps = static_cast<std::int64_t>(d.imu.size());
  const std::int64_t every = steps_per_output(s, d.dt);
  const double tol = 1e-3 * d.dt;  // time matching [s]
  std::size_t fix = 0, truth_at = 0;
  int epoch = 0;
  const int epochs = out.layout.epochs();
  for (std::int64_t k = 0; k <= steps; ++k) {
    if (stop && k % 256 == 0 && stop->load(std::memory_order_relaxed)) {
      out.interrupted = true;
      return out;
    }
    const double t = d.t0 + static_cast<double>(k) * d.dt;
    // 1. The fixes of this epoch (a fix between epochs is taken at the next one).
    while (fix < d.gnss.size() && d.gnss[fix].time <= t + tol) {
      const RecordedFix& f = d.gnss[fix++];
      FilterBeliefs b = beliefs;  // R from the fix's own sigma
      b.gnss_position_var_ned = f.position_sigma_ned.cwiseAbs2();
      b.gnss_velocity_var_ned = f.velocity_sigma_ned.cwiseAbs2();
      b.fuse_velocity = beliefs.fuse_velocity && f.has_velocity;
      const nav::UpdateResult u = fuse_gnss_fix<N>(filter, b, f.r_ea_e, f.v_ea_e);
      if (rec.nis_count < rec.nis.size()) rec.add_nis(f.time, u.nis);
      if (u.accepted) ++out.updates; else ++out.rejected;
    }
    // 2. Statistics epoch, against the truth row at this time (nearest within dt / 2).
    if (k % every == 0 && epoch < epochs) {
      filter.flush_covariance();
      if (d.truth && d.truth_time) {
        const std::vector<double>& tt = *d.truth_time;
        while (truth_at + 1 < tt.size() && tt[truth_at + 1] <= t + 0.5 * d.dt) ++truth_at;
        if (!tt.empty() && std::abs(tt[truth_at] - t) <= 0.5 * d.dt) {
          const nav::NavState& T = (*d.truth)[truth_at];
          const nav::Geodetic gt = nav::ecef_to_geodetic(T.r_eb_e);
          const Matrix3d C_n_e = nav::C_e_n(gt.latitude, gt.longitude);
          const nav::NavError e = nav::nav_error(filter.solution(), T);
          const auto& P = filter.P();
          const int blocks[3] = {nav::ix::pos, nav::ix::vel, nav::ix::att};
          for (int g = 0; g < 3; ++g) {
            const int b = blocks[g];
            rec.error[static_cast<std::size_t>(g)].row(epoch) = (C_n_e * e.segment<3>(b)).transpose();
            rec.variance[static_cast<std::size_t>(g)].row(epoch) =
                (C_n_e * P.template block<3, 3>(b, b) * C_n_e.transpose()).diagonal().transpose();
            // eps = -e (x^ - x_true in the filter's convention; the sign does not change the NEES)
            const Vector3d v = e.segment<3>(b);
            rec.nees[static_cast<std::size_t>(g)](epoch) = v.dot(P.template block<3, 3>(b, b).llt().solve(v));
          }
        }
      }
      ++epoch;
    }
    if (k == steps) break;
    filter.propagate(d.imu[static_cast<std::size_t>(k)], d.dt);
  }
  rec.rejected_updates = out.rejected;
  return out;
}

}  // namespace

ReplayResult replay(const Scenario& s, const RecordedData& d, const std::atomic<bool>* stop) {
  if (d.imu.empty()) throw std::invalid_argument("replay: no IMU increments");
  if (!(d.dt > 0.0)) throw std::invalid_argument("replay: the IMU interval must be positive");
  switch (nav::state_layout(s.filter.options).size) {
#define NAVMC_REPLAY_CASE(N) \
  case N:                    \
    return replay_n<N>(s, d, stop);
    NAVMC_FOR_EACH_LOOSE_STATE_SIZE(NAVMC_REPLAY_CASE)
#undef NAVMC_REPLAY_CASE
    default:
      throw std::logic_error("replay: no filter of " + std::to_string(nav::state_layout(s.filter.options).size) +
                             " states");
  }
}

}  // namespace navmc::engine
