// A user's program against the installed navmc: geodetic_to_ecef from
// navmc::nav, and ConsistencyCheck from navmc::analysis on a toy scalar
// Kalman filter (random walk observed in white noise, matched models).
// Exit 0 and "consumer: OK" when both work.
#include <cmath>
#include <cstdio>
#include <random>

#include "analysis/metrics/consistency.hpp"
#include "nav/core/earth.hpp"

int main() {
  // WGS-84 at latitude 45 deg, longitude 0, height 0 (docs/CHECK_VALUES.md):
  // r^e = (4517590.8788, 0, 4487348.4089) m.
  const double deg = std::acos(-1.0) / 180.0;
  const Eigen::Vector3d r_eb_e = navmc::nav::geodetic_to_ecef({45.0 * deg, 0.0, 0.0});
  const double ecef_error = (r_eb_e - Eigen::Vector3d(4517590.8788, 0.0, 4487348.4089)).norm();
  std::printf("geodetic_to_ecef(45 deg, 0, 0) = (%.4f, %.4f, %.4f) m, off by %.2e m\n", r_eb_e.x(), r_eb_e.y(),
              r_eb_e.z(), ecef_error);

  // A matched scalar filter, 100 trials x 100 epochs: x_k = x_{k-1} + w, z = x + v,
  // q = r = 1. Uniform draws from mt19937_64 (specified exactly by the standard),
  // normals by Box-Muller, so the program does not depend on the standard library.
  constexpr int trials = 100, epochs = 100;
  navmc::analysis::ConsistencyCheck check(epochs, /*nees_dof=*/1, /*nis_dof=*/1);
  std::mt19937_64 engine(12345);
  auto normal = [&engine]() {
    const double u1 = (static_cast<double>(engine() >> 11) + 0.5) * 0x1.0p-53;
    const double u2 = (static_cast<double>(engine() >> 11) + 0.5) * 0x1.0p-53;
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::acos(-1.0) * u2);
  };
  for (int trial = 0; trial < trials; ++trial) {
    double x = 2.0 * normal(), x_hat = 0.0, P = 4.0;
    for (int k = 0; k < epochs; ++k) {
      x += normal();
      const double z = x + normal();
      P += 1.0;
      const double S = P + 1.0, nu = z - x_hat, K = P / S;
      check.add_innovation(k, Eigen::Matrix<double, 1, 1>(nu), Eigen::Matrix<double, 1, 1>(S));
      x_hat += K * nu;
      P *= 1.0 - K;
      check.add_error(k, Eigen::Matrix<double, 1, 1>(x_hat - x), Eigen::Matrix<double, 1, 1>(P));
    }
  }
  const navmc::analysis::Verdict v = check.verdict();
  std::printf("%s\n", v.describe().c_str());
  // ANEES of 100 trials of a 1-dof error at the last epoch: a chi-square(100)/100 draw.
  std::printf("ANEES at the last epoch %.3f, bounds [%.3f, %.3f]\n", check.anees(epochs - 1),
              check.anees_bounds(epochs - 1).lower, check.anees_bounds(epochs - 1).upper);

  const bool ok = ecef_error < 1e-3 && check.epochs() == epochs && check.trials(0) == trials && v.epochs_checked == epochs;
  std::printf("consumer: %s\n", ok ? "OK" : "FAILED");
  return ok ? 0 : 1;
}
