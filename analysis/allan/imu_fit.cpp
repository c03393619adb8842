// The fit of a static log; see imu_fit.hpp.
#include "analysis/allan/imu_fit.hpp"

#include <stdexcept>
#include <string>

#include "analysis/allan/allan.hpp"

namespace navmc::analysis {

ImuAllanFit fit_imu_log(const ImuLog& log, const AllanFitOptions& options) {
  const std::int64_t n = log.samples;
  if (n < kImuFitMinSamples || log.increments.size() != static_cast<std::size_t>(n) * 6 || !(log.dt > 0.0))
    throw std::invalid_argument("fit_imu_log: a log of at least 64 samples with six channels is needed");
  double mean[6] = {0, 0, 0, 0, 0, 0};
  for (std::int64_t k = 0; k < n; ++k)
    for (int c = 0; c < 6; ++c) mean[c] += log.increments[static_cast<std::size_t>(k * 6 + c)];
  for (double& m : mean) m /= static_cast<double>(n);
  AllanAccumulator acc(n, 6, octave_cluster_sizes(n));
  double x[6];
  for (std::int64_t k = 0; k < n; ++k) {
    for (int c = 0; c < 6; ++c) x[c] = log.increments[static_cast<std::size_t>(k * 6 + c)] - mean[c];
    acc.add(x);
  }
  ImuAllanFit r;
  r.dt = log.dt;
  r.samples = n;
  r.cluster_size = acc.cluster_sizes();
  for (const std::int64_t m : r.cluster_size) r.tau.push_back(static_cast<double>(m) * log.dt);
  const Eigen::MatrixXd adev = acc.adev(log.dt);
  r.gyro_adev = adev.leftCols(3);
  r.accel_adev = adev.rightCols(3);
  auto fit = [&](const char* triad, const Eigen::MatrixXd& adev) {
    try {
      return fit_allan({r.tau, r.cluster_size, n, adev}, options);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string(triad) + " " + e.what());
    }
  };
  r.gyro = fit("gyro", r.gyro_adev);
  r.accel = fit("accel", r.accel_adev);
  return r;
}

}  // namespace navmc::analysis
