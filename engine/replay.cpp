#include "engine/replay.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>

#include "engine/beliefs.hpp"
#include "engine/capacity.hpp"
#include "engine/step_loop.hpp"
#include "engine/trial_sensors.hpp"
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

namespace {

// The export as a run of the step loop: the trial's own sensors, recorded
// instead of fused. Statistics epochs at every IMU epoch record the truth.
class ExportRun {
 public:
  ExportRun(const Scenario& s, const sim::Truth& truth, std::int64_t trial, RecordedData& d)
      : s_(s), truth_(truth), sensors_(s, truth, trial), d_(d) {
    pos_sigma_ = (s.gnss.position_noise.cwiseAbs2() + s.gnss.correlated_position_error.sigma.cwiseAbs2()).cwiseSqrt();
  }
  nav::NavState initial_ins() { return sensors_.initial_ins(); }
  bool gnss_epoch(std::int64_t k, double t, int, bool) {
    const sim::GnssFix f = sensors_.fix(k, t);
    RecordedFix r;
    r.time = t;
    r.r_ea_e = f.r_ea_e;
    r.v_ea_e = f.v_ea_e;
    r.has_velocity = f.has_velocity;
    r.position_sigma_ned = pos_sigma_;
    r.velocity_sigma_ned = s_.gnss.velocity_noise;
    d_.gnss.push_back(r);
    return true;
  }
  bool aid_epoch(std::int64_t, int, const AidsDue&, bool) { return true; }  // (trial_data refuses aids)
  bool statistics_epoch(std::int64_t k, int) {
    d_.truth_time->push_back(static_cast<double>(k) * d_.dt);
    d_.truth->push_back(truth_.state(k));
    return true;
  }
  bool imu_interval(std::int64_t k) {
    d_.imu.push_back(sensors_.imu(k));
    return false;
  }

 private:
  const Scenario& s_;
  const sim::Truth& truth_;
  TrialSensors sensors_;
  RecordedData& d_;
  Vector3d pos_sigma_;
};

}  // namespace

RecordedData trial_data(const Scenario& s, const sim::Truth& truth, std::int64_t trial) {
  if (s.gnss.enabled && s.gnss.uses_satellites())
    throw std::invalid_argument("gnss.solution: least_squares cannot be exported yet (only gnss.solution: fix)");
  if (s.filter.aiding.any())
    throw std::invalid_argument("filter.aiding: land-vehicle aiding cannot be exported yet");
  RecordedData d;
  d.dt = 1.0 / s.imu.rate_hz;
  Schedule schedule = scenario_schedule(s);
  schedule.output_every = 1;  // the truth at every IMU epoch
  schedule.epochs = static_cast<int>(schedule.steps) + 1;
  d.imu.reserve(static_cast<std::size_t>(schedule.steps));
  d.truth_time.emplace();
  d.truth.emplace();
  ExportRun run(s, truth, trial, d);
  d.initial = run.initial_ins();
  run_schedule(schedule, run, nullptr);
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

// The replay as a run of the step loop: the scenario's filter on the
// recorded increments, the recorded fixes at the IMU epoch of their time (a
// fix between epochs is taken at the next one), errors against the recorded
// truth where there is one.
template <int N>
class ReplayRun {
 public:
  ReplayRun(const Scenario& s, const RecordedData& d, ReplayResult& out)
      : d_(d), out_(out), beliefs_(make_beliefs(s)), filter_(make_filter(d, beliefs_)) {}

  bool gnss_epoch(std::int64_t, double, int j, bool) {
    const RecordedFix& f = d_.gnss[static_cast<std::size_t>(j)];
    FilterBeliefs b = beliefs_;  // R from the fix's own sigma
    b.gnss_position_var_ned = f.position_sigma_ned.cwiseAbs2();
    b.gnss_velocity_var_ned = f.velocity_sigma_ned.cwiseAbs2();
    b.fuse_velocity = beliefs_.fuse_velocity && f.has_velocity;
    const nav::UpdateResult u = fuse_gnss_fix<N>(filter_, b, f.r_ea_e, f.v_ea_e);
    analysis::TrialRecord& rec = out_.record;
    if (rec.nis_count < rec.nis.size()) rec.add_nis(f.time, u.nis);
    if (u.accepted)
      ++out_.updates;
    else
      ++out_.rejected;
    return true;
  }
  bool aid_epoch(std::int64_t, int, const AidsDue&, bool) { return true; }  // (recorded data has no aids yet)
  // The statistics epoch against the truth row at this time (nearest within dt / 2).
  bool statistics_epoch(std::int64_t k, int epoch) {
    filter_.flush_covariance();
    if (!d_.truth || !d_.truth_time) return true;
    const double t = d_.t0 + static_cast<double>(k) * d_.dt;
    const std::vector<double>& tt = *d_.truth_time;
    while (truth_at_ + 1 < tt.size() && tt[truth_at_ + 1] <= t + 0.5 * d_.dt) ++truth_at_;
    if (tt.empty() || std::abs(tt[truth_at_] - t) > 0.5 * d_.dt) return true;
    const nav::NavState& T = (*d_.truth)[truth_at_];
    const nav::Geodetic gt = nav::ecef_to_geodetic(T.r_eb_e);
    const Matrix3d C_n_e = nav::C_e_n(gt.latitude, gt.longitude);
    const nav::NavError e = nav::nav_error(filter_.solution(), T);
    const auto& P = filter_.P();
    const int blocks[3] = {nav::ix::pos, nav::ix::vel, nav::ix::att};
    analysis::TrialRecord& rec = out_.record;
    for (int g = 0; g < 3; ++g) {
      const int b = blocks[g];
      rec.error[static_cast<std::size_t>(g)].row(epoch) = (C_n_e * e.segment<3>(b)).transpose();
      rec.variance[static_cast<std::size_t>(g)].row(epoch) =
          (C_n_e * P.template block<3, 3>(b, b) * C_n_e.transpose()).diagonal().transpose();
      // eps = -e (x^ - x_true in the filter's convention; the sign does not change the NEES)
      const Vector3d v = e.segment<3>(b);
      rec.nees[static_cast<std::size_t>(g)](epoch) = v.dot(P.template block<3, 3>(b, b).llt().solve(v));
    }
    return true;
  }
  bool imu_interval(std::int64_t k) {
    filter_.propagate(d_.imu[static_cast<std::size_t>(k)], d_.dt);
    return false;
  }

 private:
  // P0's NED frame: at the truth's first position when there is a truth (as a
  // trial resolves it at the true initial position), else at the initial state.
  static nav::InsGnssFilter<N> make_filter(const RecordedData& d, const FilterBeliefs& beliefs) {
    const nav::Geodetic g0 =
        nav::ecef_to_geodetic(d.truth && !d.truth->empty() ? d.truth->front().r_eb_e : d.initial.r_eb_e);
    return nav::InsGnssFilter<N>(beliefs.config, d.initial,
                                 initial_covariance<N>(beliefs.prior, nav::C_e_n(g0.latitude, g0.longitude),
                                                       nav::state_layout(beliefs.config)),
                                 nav::ImuErrorEstimate{});
  }

  const RecordedData& d_;
  ReplayResult& out_;
  FilterBeliefs beliefs_;
  nav::InsGnssFilter<N> filter_;
  std::size_t truth_at_ = 0;
};

// The schedule of recorded data: its own interval and span, the scenario's
// output rate, each fix at the first IMU epoch at or after its time (1e-3 dt
// tolerance).
Schedule replay_schedule(const Scenario& s, const RecordedData& d, int epochs) {
  Schedule sc;
  sc.t0 = d.t0;
  sc.dt = d.dt;
  sc.steps = static_cast<std::int64_t>(d.imu.size());
  sc.output_every = steps_per_output(s, d.dt);
  sc.epochs = epochs;
  const double tol = 1e-3 * d.dt;  // time matching [s]
  std::size_t fix = 0;
  for (std::int64_t k = 0; k <= sc.steps && fix < d.gnss.size(); ++k) {
    const double t = d.t0 + static_cast<double>(k) * d.dt;
    for (; fix < d.gnss.size() && d.gnss[fix].time <= t + tol; ++fix) sc.gnss_steps.push_back(k);
  }
  return sc;
}

template <int N>
ReplayResult replay_n(const Scenario& s, const RecordedData& d, const std::atomic<bool>* stop) {
  ReplayResult out;
  out.layout = replay_layout(s, d);
  out.record.resize(out.layout);
  out.record.trial = 0;
  ReplayRun<N> run(s, d, out);
  const LoopResult r = run_schedule(replay_schedule(s, d, out.layout.epochs()), run, stop);
  if (r.end == LoopEnd::stopped) {
    out.interrupted = true;
    return out;
  }
  out.record.rejected_updates = out.rejected;
  return out;
}

}  // namespace

ReplayResult replay(const Scenario& s, const RecordedData& d, const std::atomic<bool>* stop) {
  if (d.imu.empty()) throw std::invalid_argument("replay: no IMU increments");
  if (!(d.dt > 0.0)) throw std::invalid_argument("replay: the IMU interval must be positive");
  return with_capacity(nav::state_layout(s.filter.options).size,
                       [&](auto N) { return replay_n<N()>(s, d, stop); });
}

}  // namespace navmc::engine
