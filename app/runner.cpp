#include "app/runner.hpp"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "analysis/metrics/chi_square.hpp"
#include "app/progress.hpp"
#include "nav/core/earth.hpp"
#include "nav/core/rotation.hpp"
#include "nav/filter/ins_gnss_filter.hpp"
#include "nav/filter/kalman.hpp"
#include "nav/ins/error_state.hpp"
#include "sim/gnss/gnss_model.hpp"
#include "sim/imu/imu_model.hpp"
#include "sim/random/rng.hpp"
#ifdef NAVMC_MPI  // MPI hook (issue 11), -DNAVMC_MPI=ON only
#include "app/mpi/distributed.hpp"
#endif

namespace navmc::app {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// Minimum prior variances, so that P0 stays invertible when a scenario has an
// exact initial state or an ideal IMU (NEES needs P^-1). Far below any real error.
constexpr double kMinVarAttitude = 1e-18;  // [rad^2]     (1 nrad)
constexpr double kMinVarVelocity = 1e-12;  // [m^2/s^2]   (1 um/s)
constexpr double kMinVarPosition = 1e-6;   // [m^2]       (1 mm)
constexpr double kMinVarAccel = 1e-16;     // [m^2/s^4]   (1e-8 m/s^2 ~ 1 ng)
constexpr double kMinVarGyro = 1e-22;      // [rad^2/s^2] (1e-11 rad/s)
constexpr double kMinVarScale = 1e-16;     // [-]         (1e-8)

Vector3d sq(const Vector3d& v) { return v.cwiseProduct(v); }

// Numerical health of a trial's filter (issue 8): state and covariance finite,
// P symmetric, and P positive semi-definite within rounding (its smallest
// eigenvalue above -1e-9 of its largest). Strict positive-definiteness (LLT)
// would flag a noise-free free-inertial run, whose P is exactly PSD but has a
// condition number beyond 1e16 once the vertical channel has grown.
// L (optional): receives the Cholesky factor of P when the fast path proves
// P positive definite (*have_L = true), for the NEES of the same epoch.
template <int N>
bool filter_healthy(const nav::InsGnssFilter<N>& f, Eigen::Matrix<double, N, N>* L = nullptr,
                    bool* have_L = nullptr) {
  if (have_L) *have_L = false;
  const auto& P = f.P();
  if (!P.allFinite() || !f.x().allFinite() || !f.ins().r_eb_e.allFinite() || !f.ins().v_eb_e.allFinite() ||
      !f.ins().C_b_e.allFinite())
    return false;
  const double scale = P.cwiseAbs().maxCoeff();
  if (!((P - P.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * scale)) return false;
  // Fast path (nearly every call): a successful Cholesky factorization proves
  // P positive definite up to its backward error, ~N eps |P| = 1e-14 |P|, far
  // inside the -1e-9 tolerance below; only a failed one needs the eigenvalues.
  Eigen::Matrix<double, N, N> L_local;
  if (nav::cholesky<N>(P, L ? *L : L_local)) {
    if (have_L) *have_L = true;
    return true;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> es(P, Eigen::EigenvaluesOnly);
  if (es.info() != Eigen::Success) return false;
  return es.eigenvalues()(0) >= -1e-9 * std::abs(es.eigenvalues()(N - 1));
}

// A statistics epoch the ensemble can absorb: every error and its square (the
// accumulator's mean square) finite, every variance finite, no infinite NEES
// (a NaN NEES, from a P that LLT cannot factor, is skipped by the accumulator).
// A trial whose errors grow beyond 1e154 has diverged even while P looks healthy.
bool epoch_finite(const analysis::TrialRecord& rec, int k) {
  for (std::size_t g = 0; g < rec.error.size(); ++g)
    if (!rec.error[g].row(k).cwiseAbs2().allFinite() || !rec.variance[g].row(k).allFinite()) return false;
  for (const auto& n : rec.nees)
    if (std::isinf(n(k))) return false;
  return true;
}

// Prior variance of one error term: a trial draws value + sigma n, which the
// filter (not knowing the value) treats as zero-mean with variance sigma^2 + value^2.
Vector3d prior_var(const Vector3d& sigma, const Vector3d& value, double floor) {
  return (sq(sigma) + sq(value)).cwiseMax(floor);
}

Matrix3d ned_to_ecef_cov(const Matrix3d& C_e_n, const Vector3d& var_ned) {
  return C_e_n.transpose() * var_ned.asDiagonal() * C_e_n;
}

// The filter's beliefs about the IMU, derived from filter.model.imu.
nav::ImuNoiseModel noise_model(const Scenario& s) {
  const sim::ImuSpec& m = s.filter.model_imu;
  nav::ImuNoiseModel n;
  n.accel_noise = m.accel.noise;
  n.gyro_noise = m.gyro.noise;
  const bool gm = s.filter.bias_model == FilterBiasModel::gauss_markov;
  auto setup = [&](const sim::SensorSpec& t, nav::BiasModel& model, Vector3d& psd, double& tau, Vector3d& gm_sigma) {
    if (gm && t.bias_instability.correlation_time > 0.0) {
      // First-order Gauss-Markov state with the configured correlation time; its
      // steady sigma covers the in-run instability (the turn-on part enters P0).
      model = nav::BiasModel::gauss_markov;
      tau = t.bias_instability.correlation_time;
      gm_sigma = t.bias_instability.sigma;
      psd = sq(t.random_walk);
    } else {
      // Random walk: the bias random walk plus the Gauss-Markov instability
      // approximated by its driving PSD 2 sigma^2 / tau (exact for t << tau).
      model = nav::BiasModel::random_walk;
      psd = sq(t.random_walk);
      if (t.bias_instability.correlation_time > 0.0)
        psd += 2.0 * sq(t.bias_instability.sigma) / t.bias_instability.correlation_time;
    }
  };
  setup(m.accel, n.accel_bias_model, n.accel_bias_psd, n.accel_bias_tau, n.accel_bias_gm_sigma);
  setup(m.gyro, n.gyro_bias_model, n.gyro_bias_psd, n.gyro_bias_tau, n.gyro_bias_gm_sigma);
  return n;
}

template <int N>
Eigen::Matrix<double, N, N> initial_covariance(const Scenario& s, const Matrix3d& C_e_n) {
  using Cov = Eigen::Matrix<double, N, N>;
  const InitialErrorSpec& ie = s.filter.model_initial;
  const sim::ImuSpec& m = s.filter.model_imu;
  Cov P = Cov::Zero();
  P.template block<3, 3>(nav::ix::att, nav::ix::att) =
      ned_to_ecef_cov(C_e_n, prior_var(ie.attitude_sigma, ie.attitude_value, kMinVarAttitude));
  P.template block<3, 3>(nav::ix::vel, nav::ix::vel) =
      ned_to_ecef_cov(C_e_n, prior_var(ie.velocity_sigma, ie.velocity_value, kMinVarVelocity));
  P.template block<3, 3>(nav::ix::pos, nav::ix::pos) =
      ned_to_ecef_cov(C_e_n, prior_var(ie.position_sigma, ie.position_value, kMinVarPosition));
  auto bias_var = [](const sim::SensorSpec& t, double floor) -> Vector3d {
    return (sq(t.bias.sigma) + sq(t.bias.value) + sq(t.bias_instability.sigma)).cwiseMax(floor);
  };
  P.template block<3, 3>(nav::ix::ba, nav::ix::ba) = bias_var(m.accel, kMinVarAccel).asDiagonal();
  P.template block<3, 3>(nav::ix::bg, nav::ix::bg) = bias_var(m.gyro, kMinVarGyro).asDiagonal();
  if constexpr (N >= 21) {
    P.template block<3, 3>(nav::ix::sa, nav::ix::sa) =
        prior_var(m.accel.scale_factor.sigma, m.accel.scale_factor.value, kMinVarScale).asDiagonal();
    P.template block<3, 3>(nav::ix::sg, nav::ix::sg) =
        prior_var(m.gyro.scale_factor.sigma, m.gyro.scale_factor.value, kMinVarScale).asDiagonal();
  }
  if constexpr (N >= 33) {
    for (int k = 0; k < 6; ++k) {
      const int r = nav::offdiag_row[k], c = nav::offdiag_col[k];
      auto v = [&](const sim::MatrixTerm& t) {
        return std::max(t.sigma(r, c) * t.sigma(r, c) + t.value(r, c) * t.value(r, c), kMinVarScale);
      };
      P(nav::ix::ma + k, nav::ix::ma + k) = v(m.accel.cross_coupling);
      P(nav::ix::mg + k, nav::ix::mg + k) = v(m.gyro.cross_coupling);
    }
  }
  return P;
}

// Sensor-error groups in the statistics, in state order.
struct SensorGroups {
  int accel_bias = -1, gyro_bias = -1, accel_sf = -1, gyro_sf = -1, accel_cc = -1, gyro_cc = -1;
};

template <int N>
void run_trial_n(const Scenario& s, const sim::Truth& truth, std::int64_t trial, analysis::TrialRecord& rec,
                 const std::atomic<bool>* stop) {
  using Filter = nav::InsGnssFilter<N>;
  using StateVector = Eigen::Matrix<double, N, 1>;
  rec.reset();
  rec.trial = static_cast<int>(trial);
  const double dt = 1.0 / s.imu.rate_hz;
  const std::int64_t steps = s.imu_steps();
  const std::int64_t out_every = s.steps_per_output();
  const std::int64_t gnss_every = s.gnss.enabled ? s.steps_per_gnss() : 0;

  // Random streams of this trial: fixed by (seed, trial, stream) only.
  sim::Rng rng_init(s.seed, static_cast<std::uint64_t>(trial), sim::stream::initial_errors);
  sim::Rng rng_imu_const(s.seed, static_cast<std::uint64_t>(trial), sim::stream::imu_turn_on);
  sim::Rng rng_imu_run(s.seed, static_cast<std::uint64_t>(trial), sim::stream::imu_in_run);
  sim::Rng rng_gnss(s.seed, static_cast<std::uint64_t>(trial), sim::stream::gnss_noise);

  const sim::ImuErrors errors = sim::draw_imu_errors(s.imu, rng_imu_const);
  sim::ImuSensor imu(s.imu, errors, dt, rng_imu_run);
  sim::GnssReceiver gnss(s.gnss, rng_gnss);

  // Initial INS state: truth plus the trial's NED errors.
  const nav::NavState truth0 = truth.state(0);
  const nav::Geodetic g0 = nav::ecef_to_geodetic(truth0.r_eb_e);
  const Matrix3d C_e_n0 = nav::C_e_n(g0.latitude, g0.longitude);
  const InitialErrorSpec& ie = s.initial_errors;
  auto draw = [&](const Vector3d& value, const Vector3d& sigma) {
    return Vector3d(value + sigma.cwiseProduct(Vector3d(rng_init.normal(), rng_init.normal(), rng_init.normal())));
  };
  nav::NavError dx0;
  dx0.segment<3>(0) = C_e_n0.transpose() * draw(ie.attitude_value, ie.attitude_sigma);
  dx0.segment<3>(3) = C_e_n0.transpose() * draw(ie.velocity_value, ie.velocity_sigma);
  dx0.segment<3>(6) = C_e_n0.transpose() * draw(ie.position_value, ie.position_sigma);
  // remove_nav_error(x, -dx) = the state with error +dx relative to x.
  const nav::NavState ins0 = nav::remove_nav_error(truth0, -dx0);

  nav::FilterConfig cfg;
  cfg.architecture = s.filter.architecture;
  cfg.states = s.filter.states;
  cfg.discretization = s.filter.discretization;
  cfg.gravity_gradient = s.filter.gravity_gradient;
  cfg.covariance_interval = s.filter.covariance_interval;
  cfg.imu = noise_model(s);
  cfg.lever_arm_b = s.filter.model_gnss.lever_arm_b;
  const int meas_dim = s.filter.use_velocity ? 6 : 3;
  cfg.gate_threshold = s.filter.gate_probability > 0.0
                           ? analysis::chi2_quantile(s.filter.gate_probability, meas_dim)
                           : 0.0;
  Filter filter(cfg, ins0, initial_covariance<N>(s, C_e_n0), nav::ImuErrorEstimate{});

  // The filter's GNSS noise model (NED variances) and its correlated part.
  const sim::GnssSpec& mg = s.filter.model_gnss;
  const Vector3d Rp_ned = sq(mg.position_noise) + sq(mg.correlated_position_error.sigma);
  const Vector3d Rv_ned = sq(mg.velocity_noise);

  const auto& L = s.imu;  // for readability below
  (void)L;
  const int n_groups = static_cast<int>(rec.error.size());
  (void)n_groups;

  int out_k = 0;
  // The next GNSS and statistics steps (counters: no integer division per IMU step).
  std::int64_t next_gnss = gnss_every, next_out = 0;
  for (std::int64_t k = 0; k <= steps; ++k) {
    // Stop promptly on SIGINT even when statistics epochs are far apart
    // (every 256 IMU steps: well under a millisecond of work).
    if (stop && k % 256 == 0 && stop->load(std::memory_order_relaxed)) {
      rec.mark_diverged(-2);  // aborted: the runner discards it
      return;
    }
    const double t = static_cast<double>(k) * dt;
    const bool output_epoch = k == next_out;  // k % out_every == 0
    if (output_epoch) next_out += out_every;
    const bool record_epoch = output_epoch && out_k < rec.error.front().rows();
    // 1. GNSS update at this epoch.
    const bool gnss_epoch = gnss_every > 0 && k == next_gnss;  // k % gnss_every == 0, k > 0
    if (gnss_epoch) next_gnss += gnss_every;
    if (gnss_epoch && !s.gnss.in_outage(t)) {
      const sim::GnssFix fix = gnss.measure(t, truth.state(k), truth.w_ib_b[static_cast<std::size_t>(k)]);
      const nav::NavState sol = filter.solution();
      const nav::Geodetic ge = nav::ecef_to_geodetic(sol.r_eb_e);
      const Matrix3d C = nav::C_e_n(ge.latitude, ge.longitude);
      nav::UpdateResult r;
      if (s.filter.use_velocity && s.gnss.velocity) {
        Eigen::Matrix<double, 6, 6> R = Eigen::Matrix<double, 6, 6>::Zero();
        R.block<3, 3>(0, 0) = ned_to_ecef_cov(C, Rp_ned);
        R.block<3, 3>(3, 3) = ned_to_ecef_cov(C, Rv_ned);
        r = filter.update_position_velocity(fix.r_ea_e, fix.v_ea_e, R);
      } else {
        r = filter.update_position(fix.r_ea_e, ned_to_ecef_cov(C, Rp_ned));
      }
      if (rec.nis_count < rec.nis.size()) rec.add_nis(t, r.nis);
      // (a statistics epoch at this step checks the same P below, and shares its factor with the NEES)
      if (!std::isfinite(r.nis) || (!record_epoch && !filter_healthy(filter))) {
        rec.mark_diverged(out_k);
        break;
      }
    }
    // 2. Statistics epoch.
    if (record_epoch) {
      if (stop && stop->load(std::memory_order_relaxed)) {
        rec.mark_diverged(-2);  // aborted: the runner discards it
        return;
      }
      filter.flush_covariance();
      Eigen::Matrix<double, N, N> L_P;  // P = L_P L_P^T, shared by the health check and the NEES
      bool have_L = false;
      if (!filter_healthy(filter, &L_P, &have_L)) {
        rec.mark_diverged(out_k);
        break;
      }
      const nav::NavState T = truth.state(k);
      const nav::Geodetic gt = nav::ecef_to_geodetic(T.r_eb_e);
      const Matrix3d C = nav::C_e_n(gt.latitude, gt.longitude);
      const nav::NavState sol = filter.solution();
      const nav::NavError e = nav::nav_error(sol, T);
      const auto& P = filter.P();
      auto put = [&](int g, const Vector3d& err_e, int block) {
        rec.error[g].row(out_k) = (C * err_e).transpose();
        rec.variance[g].row(out_k) = (C * P.template block<3, 3>(block, block) * C.transpose()).diagonal().transpose();
      };
      put(0, e.segment<3>(6), nav::ix::pos);
      put(1, e.segment<3>(3), nav::ix::vel);
      put(2, e.segment<3>(0), nav::ix::att);
      // Sensor-error estimation errors: total estimate minus the true value.
      const nav::ImuErrorEstimate est = filter.sensor_estimate();
      const Vector3d b_a = imu.accel_bias(), b_g = imu.gyro_bias();
      const sim::ImuErrors& te = imu.errors();
      StateVector eps = StateVector::Zero();  // x^ - x_true, filter state convention
      eps.template segment<9>(0) = -e;
      rec.error[3].row(out_k) = (est.b_a - b_a).transpose();
      rec.variance[3].row(out_k) = P.template block<3, 3>(nav::ix::ba, nav::ix::ba).diagonal().transpose();
      rec.error[4].row(out_k) = (est.b_g - b_g).transpose();
      rec.variance[4].row(out_k) = P.template block<3, 3>(nav::ix::bg, nav::ix::bg).diagonal().transpose();
      eps.template segment<3>(nav::ix::ba) = est.b_a - b_a;
      eps.template segment<3>(nav::ix::bg) = est.b_g - b_g;
      if constexpr (N >= 21) {
        const Vector3d ea = est.M_a.diagonal() - te.M_a.diagonal();
        const Vector3d eg = est.M_g.diagonal() - te.M_g.diagonal();
        rec.error[5].row(out_k) = ea.transpose();
        rec.variance[5].row(out_k) = P.template block<3, 3>(nav::ix::sa, nav::ix::sa).diagonal().transpose();
        rec.error[6].row(out_k) = eg.transpose();
        rec.variance[6].row(out_k) = P.template block<3, 3>(nav::ix::sg, nav::ix::sg).diagonal().transpose();
        eps.template segment<3>(nav::ix::sa) = ea;
        eps.template segment<3>(nav::ix::sg) = eg;
      }
      if constexpr (N >= 33) {
        for (int j = 0; j < 6; ++j) {
          const int r = nav::offdiag_row[j], c = nav::offdiag_col[j];
          const double ea = est.M_a(r, c) - te.M_a(r, c), eg = est.M_g(r, c) - te.M_g(r, c);
          rec.error[7](out_k, j) = ea;
          rec.variance[7](out_k, j) = P(nav::ix::ma + j, nav::ix::ma + j);
          rec.error[8](out_k, j) = eg;
          rec.variance[8](out_k, j) = P(nav::ix::mg + j, nav::ix::mg + j);
          eps(nav::ix::ma + j) = ea;
          eps(nav::ix::mg + j) = eg;
        }
      }
      // NEES (frame-invariant; computed in ECEF): position, velocity, attitude, full.
      auto nees3 = [&](int block) {
        const Vector3d v = eps.template segment<3>(block);
        return v.dot(P.template block<3, 3>(block, block).llt().solve(v));
      };
      rec.nees[0](out_k) = nees3(nav::ix::pos);
      rec.nees[1](out_k) = nees3(nav::ix::vel);
      rec.nees[2](out_k) = nees3(nav::ix::att);
      // eps^T P^-1 eps = |L^-1 eps|^2
      rec.nees[3](out_k) = have_L ? L_P.template triangularView<Eigen::Lower>().solve(eps).squaredNorm()
                                  : eps.dot(P.llt().solve(eps));
      if (!epoch_finite(rec, out_k)) {
        rec.mark_diverged(out_k);
        break;
      }
      ++out_k;
    }
    if (k == steps) break;
    // 3. Propagate over [t_k, t_k+1] with the corrupted increments.
    filter.propagate(imu.measure(truth.increment(k)), dt);
  }
  rec.rejected_updates = filter.rejected_updates();
  rec.saturated_samples = imu.saturated_samples();
}


}  // namespace

analysis::EnsembleLayout make_layout(const Scenario& s) {
  analysis::EnsembleLayout L;
  const std::int64_t steps = s.imu_steps();
  const std::int64_t every = s.steps_per_output();
  for (std::int64_t k = 0; k <= steps; k += every) L.time.push_back(static_cast<double>(k) / s.imu.rate_hz);
  const std::vector<std::string> ned{"N", "E", "D"}, xyz{"x", "y", "z"};
  const std::vector<std::string> cc{"xy", "xz", "yx", "yz", "zx", "zy"};
  L.groups = {{"position_ned", "m", 3, ned},         {"velocity_ned", "m/s", 3, ned},
              {"attitude_ned", "rad", 3, ned},       {"accel_bias", "m/s^2", 3, xyz},
              {"gyro_bias", "rad/s", 3, xyz}};
  const int N = nav::state_count(s.filter.states);
  if (N >= 21) {
    L.groups.push_back({"accel_scale_factor", "1", 3, xyz});
    L.groups.push_back({"gyro_scale_factor", "1", 3, xyz});
  }
  if (N >= 33) {
    L.groups.push_back({"accel_cross_coupling", "1", 6, cc});
    L.groups.push_back({"gyro_cross_coupling", "1", 6, cc});
  }
  L.nees = {{"nees_position", 3}, {"nees_velocity", 3}, {"nees_attitude", 3}, {"nees", N}};
  if (s.gnss.enabled) {
    L.nis_dof = (s.filter.use_velocity && s.gnss.velocity) ? 6 : 3;
    L.nis_capacity = static_cast<int>(steps / s.steps_per_gnss()) + 1;
  }
  L.validate();
  return L;
}

void run_trial(const Scenario& s, const sim::Truth& truth, std::int64_t trial, analysis::TrialRecord& rec,
               const std::atomic<bool>* stop) {
  switch (s.filter.states) {
    case nav::StateSet::biases:
      run_trial_n<15>(s, truth, trial, rec, stop);
      break;
    case nav::StateSet::scale_factors:
      run_trial_n<21>(s, truth, trial, rec, stop);
      break;
    case nav::StateSet::cross_couplings:
      run_trial_n<33>(s, truth, trial, rec, stop);
      break;
  }
}

RunResult run_monte_carlo(const Scenario& s, const sim::Truth& truth, const RunOptions& opt) {
#ifdef NAVMC_MPI  // MPI hook (issue 11): under mpirun with several ranks, rank 0 spreads the trials over them
  if (mpi::distributed()) return mpi::run_monte_carlo_distributed(s, truth, opt);
#endif
  RunResult out;
  const analysis::EnsembleLayout layout = make_layout(s);
  out.stats = std::make_unique<analysis::EnsembleAccumulator>(layout);
  const std::int64_t first = opt.first_trial;
  const std::int64_t count = opt.trial_count >= 0 ? opt.trial_count : s.trials;
  out.trials_requested = count;
  const int threads = opt.threads > 0 ? opt.threads : omp_get_max_threads();
  // Trials run in blocks; each block's records are added in trial order, so
  // the block size (and the thread count) never changes a bit of the result.
  const std::int64_t block = std::max<std::int64_t>(4 * threads, 8);
  std::vector<analysis::TrialRecord> recs(static_cast<std::size_t>(std::min(block, std::max<std::int64_t>(count, 1))));
  for (auto& r : recs) r.resize(layout);
  std::vector<std::string> failures(recs.size());
  Progress progress(count, opt.quiet, opt.progress_label);
  const auto t0 = std::chrono::steady_clock::now();
  bool stopped = false;
  for (std::int64_t b0 = 0; b0 < count && !stopped; b0 += block) {
    const std::int64_t n = std::min(block, count - b0);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (std::int64_t i = 0; i < n; ++i) {
      // No exception may escape the parallel region: a failure is recorded per slot.
      try {
        failures[static_cast<std::size_t>(i)].clear();
        run_trial(s, truth, first + b0 + i, recs[static_cast<std::size_t>(i)], opt.stop);
      } catch (const std::exception& e) {
        failures[static_cast<std::size_t>(i)] = e.what();
      }
    }
    for (std::int64_t i = 0; i < n; ++i) {
      const auto& r = recs[static_cast<std::size_t>(i)];
      if (!failures[static_cast<std::size_t>(i)].empty())
        throw std::runtime_error("trial " + std::to_string(first + b0 + i) + ": " + failures[static_cast<std::size_t>(i)]);
      if (r.status == analysis::TrialStatus::diverged && r.diverged_epoch == -2) {
        stopped = true;  // interrupted: keep only the trials before it, in order
        break;
      }
      if (r.status == analysis::TrialStatus::diverged && !opt.quiet)
        std::fprintf(stderr, "\nwarning: trial %lld diverged at statistics epoch %d (t = %.1f s); excluded\n",
                     static_cast<long long>(first + b0 + i), r.diverged_epoch,
                     r.diverged_epoch >= 0 ? layout.time[static_cast<std::size_t>(r.diverged_epoch)] : 0.0);
      out.stats->add(r);
      if (opt.on_trial) opt.on_trial(r);
      ++out.trials_done;
    }
    if (opt.stop && opt.stop->load()) stopped = true;
    progress.update(out.trials_done);
  }
  if (stopped) progress.abort_line();
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.complete = out.trials_done == count;
  out.summary = analysis::summarize(*out.stats);
  out.summary.run_time = out.seconds;
  out.summary.trials_per_second = out.seconds > 0 ? static_cast<double>(out.trials_done) / out.seconds : 0.0;
  return out;
}

}  // namespace navmc::app
