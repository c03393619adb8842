// The datasets of a fitted IMU model; see allan_file.hpp.
#include "analysis/io/allan_file.hpp"

#include <string>
#include <vector>

#include "analysis/metrics/ensemble.hpp"

namespace navmc::analysis::h5 {
namespace {

RowMatrixXd row_major(const Eigen::MatrixXd& m) { return m; }

void write_triad(Group& root, const char* name, const Eigen::MatrixXd& adev, const AllanFit& f, const char* rate_unit,
                 const char* noise_unit, const char* rw_unit, const char* q_unit, const char* ramp_unit) {
  Group g = root.require_group(name);
  g.write("adev", row_major(adev)).set_attr("units", rate_unit);
  g.write("lower", row_major(f.lower)).set_attr("units", rate_unit);
  g.write("upper", row_major(f.upper)).set_attr("units", rate_unit);
  g.write("fit", row_major(f.fit)).set_attr("units", rate_unit);
  g.write("edf", row_major(f.edf)).set_attr("units", "1");
  auto put = [&](const char* key, const char* units, auto get) {
    std::vector<double> v;
    for (const AxisFit& a : f.axes) v.push_back(get(a));
    g.set_attr(key, v);
    g.set_attr(std::string(key) + "_units", units);
  };
  put("noise", noise_unit, [](const AxisFit& a) { return a.terms.white; });
  put("noise_se", noise_unit, [](const AxisFit& a) { return a.white_se; });
  put("gm_sigma", rate_unit, [](const AxisFit& a) { return a.terms.gm_sigma; });
  put("gm_sigma_se", rate_unit, [](const AxisFit& a) { return a.gm_sigma_se; });
  put("random_walk", rw_unit, [](const AxisFit& a) { return a.terms.random_walk; });
  put("random_walk_se", rw_unit, [](const AxisFit& a) { return a.random_walk_se; });
  put("quantization", q_unit, [](const AxisFit& a) { return a.terms.quantization; });
  put("ramp", ramp_unit, [](const AxisFit& a) { return a.ramp; });
  put("bias_instability", rate_unit, [](const AxisFit& a) { return a.bias_instability; });
  put("min_adev", rate_unit, [](const AxisFit& a) { return a.min_adev; });
  put("taus_inside", "1", [](const AxisFit& a) { return static_cast<double>(a.taus_inside); });
  put("taus_used", "1", [](const AxisFit& a) { return static_cast<double>(a.taus_used); });
  g.set_attr("correlation_time", f.correlation_time);
  g.set_attr("correlation_time_units", "s");
  g.set_attr("correlation_time_log_se", f.correlation_time_log_se);
}

}  // namespace

void write_imu_fit(Group& root, const ImuAllanFit& fit) {
  root.write("tau", fit.tau).set_attr("units", "s");
  root.write_int64("cluster_size", fit.cluster_size);
  write_triad(root, "gyro", fit.gyro_adev, fit.gyro, "rad/s", "rad/sqrt(s)", "rad/s/sqrt(s)", "rad", "rad/s^2");
  write_triad(root, "accel", fit.accel_adev, fit.accel, "m/s^2", "m/s/sqrt(s)", "m/s^2/sqrt(s)", "m/s", "m/s^3");
}

}  // namespace navmc::analysis::h5
