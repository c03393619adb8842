#include "sim/trajectory/profile.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <string_view>
#include <system_error>

#include "nav/core/constants.hpp"
#include "nav/core/rotation.hpp"
#include "sim/trajectory/trajectory.hpp"

namespace navmc::sim {

namespace {

using nav::units::deg;

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

[[noreturn]] void bad(const std::string& path, int line, const std::string& msg) {
  throw TrajectoryError("file", path + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + msg);
}

std::string shortest(double v) {
  char b[64];
  const auto r = std::to_chars(b, b + sizeof b, v);
  return std::string(b, r.ptr);
}

}  // namespace

Profile load_profile_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) bad(path, 0, "cannot open the profile file");
  Profile P;
  P.path = path;
  std::string text;
  int line = 0;
  while (std::getline(in, text)) {
    ++line;
    const std::string_view l = trim(text);
    if (l.empty() || l.front() == '#') continue;
    double x[10];
    int n = 0;
    std::size_t pos = 0;
    while (true) {
      const std::size_t comma = l.find(',', pos);
      const std::string_view field = trim(l.substr(pos, comma == std::string_view::npos ? std::string_view::npos : comma - pos));
      if (n >= 10) bad(path, line, "more than 10 comma-separated values (time, lat, lon, height, v_N, v_E, v_D, roll, pitch, yaw)");
      double v = 0.0;
      const auto r = std::from_chars(field.data(), field.data() + field.size(), v);
      if (field.empty() || r.ec != std::errc() || r.ptr != field.data() + field.size() || !std::isfinite(v))
        bad(path, line, "value " + std::to_string(n + 1) + " '" + std::string(field) + "' is not a finite number");
      x[n++] = v;
      if (comma == std::string_view::npos) break;
      pos = comma + 1;
    }
    if (n != 10)
      bad(path, line, "expected 10 comma-separated values (time, lat, lon, height, v_N, v_E, v_D, roll, pitch, yaw), found " +
                          std::to_string(n));
    if (!P.rows.empty() && !(x[0] > P.rows.back().time))
      bad(path, line, "time " + shortest(x[0]) + " s is not after the previous row's " + shortest(P.rows.back().time) +
                          " s (rows must be in strictly increasing time order)");
    if (std::abs(x[1]) > 90.0) bad(path, line, "latitude " + shortest(x[1]) + " deg is outside [-90, 90] deg");
    if (std::abs(x[8]) > 90.0) bad(path, line, "pitch " + shortest(x[8]) + " deg is outside [-90, 90] deg");
    ProfileRow row;
    row.time = x[0];
    row.position = {x[1] * deg, x[2] * deg, x[3]};
    row.v_eb_n = Vector3d(x[4], x[5], x[6]);
    row.euler = Vector3d(x[7] * deg, x[8] * deg, x[9] * deg);
    row.line = line;
    P.rows.push_back(row);
  }
  if (P.rows.size() < 2)
    bad(path, line, "too few rows (" + std::to_string(P.rows.size()) + "); a profile needs at least 2");
  return P;
}

void write_profile_csv(const Truth& truth, const std::string& path, std::int64_t stride) {
  if (stride < 1) throw TrajectoryError("file", "write_profile_csv: stride must be at least 1");
  std::ofstream out(path);
  if (!out) throw TrajectoryError("file", path + ": cannot write the profile file");
  for (std::int64_t k = 0; k < truth.epochs(); k += stride) {
    const nav::Geodetic p = truth.geodetic(k);
    const Matrix3d C_e_n = nav::C_e_n(p.latitude, p.longitude);
    const Vector3d v = C_e_n * truth.v_eb_e[static_cast<std::size_t>(k)];
    const Vector3d e = nav::dcm_to_euler(C_e_n * truth.C_b_e(k));
    out << shortest(truth.time(k)) << ',' << shortest(p.latitude / deg) << ',' << shortest(p.longitude / deg) << ','
        << shortest(p.height) << ',' << shortest(v.x()) << ',' << shortest(v.y()) << ',' << shortest(v.z()) << ','
        << shortest(e.x() / deg) << ',' << shortest(e.y() / deg) << ',' << shortest(e.z() / deg) << '\n';
  }
  if (!out) throw TrajectoryError("file", path + ": error while writing the profile file");
}

ProfileSource::ProfileSource(const Profile& profile) {
  const auto& R = profile.rows;
  const std::size_t n = R.size();
  if (n < 2) throw TrajectoryError("file", profile.path + ": too few rows; a profile needs at least 2");
  start_ = R.front().position;
  times_.resize(n);
  v_.resize(n);
  C_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    times_[i] = R[i].time - R.front().time;
    v_[i] = R[i].v_eb_n;
    C_[i] = nav::euler_to_dcm(R[i].euler);
  }
  // Natural cubic spline of the velocity: h_{i-1} M_{i-1} + 2 (h_{i-1} + h_i) M_i + h_i M_{i+1}
  // = 6 (slope_i - slope_{i-1}), M_0 = M_{n-1} = 0; Thomas algorithm.
  m_.assign(n, Vector3d::Zero());
  if (n > 2) {
    std::vector<double> c(n, 0.0);
    std::vector<Vector3d> d(n, Vector3d::Zero());
    for (std::size_t i = 1; i + 1 < n; ++i) {
      const double h0 = times_[i] - times_[i - 1], h1 = times_[i + 1] - times_[i];
      const Vector3d rhs = 6.0 * ((v_[i + 1] - v_[i]) / h1 - (v_[i] - v_[i - 1]) / h0);
      const double a = (i > 1) ? h0 : 0.0;  // sub-diagonal (M_0 = 0)
      const double b = 2.0 * (h0 + h1);
      const double denom = b - a * c[i - 1];
      c[i] = (i + 2 < n) ? h1 / denom : 0.0;
      d[i] = (rhs - a * d[i - 1]) / denom;
    }
    for (std::size_t i = n - 2; i >= 1; --i) {
      m_[i] = d[i] - c[i] * m_[i + 1];
      if (i == 1) break;
    }
  }
  // Attitude: rotation vectors between rows and body rates at the rows.
  delta_.resize(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    delta_[i] = nav::log_so3(C_[i].transpose() * C_[i + 1]);
    if (delta_[i].norm() > 170.0 * deg)
      bad(profile.path, R[i + 1].line, "the attitude turns by more than 170 deg from the previous row; cannot interpolate");
  }
  w_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (i == 0) {
      w_[i] = delta_[0] / (times_[1] - times_[0]);
    } else if (i + 1 == n) {
      w_[i] = delta_[i - 1] / (times_[i] - times_[i - 1]);
    } else {
      // Three-point derivative on a non-uniform grid (the rotation vector of an
      // interval has the same components in the body axes at both ends).
      const double h0 = times_[i] - times_[i - 1], h1 = times_[i + 1] - times_[i];
      w_[i] = (h1 * (delta_[i - 1] / h0) + h0 * (delta_[i] / h1)) / (h0 + h1);
    }
  }
}

KinematicSample ProfileSource::sample(double t) const {
  const std::size_t n = times_.size();
  std::size_t i = static_cast<std::size_t>(std::upper_bound(times_.begin(), times_.end(), t) - times_.begin());
  i = std::clamp<std::size_t>(i == 0 ? 0 : i - 1, 0, n - 2);
  const double h = times_[i + 1] - times_[i];
  const double b = std::clamp(t - times_[i], 0.0, h), a = h - b;
  KinematicSample out;
  // Velocity: natural cubic spline.
  const Vector3d A = v_[i] / h - m_[i] * (h / 6.0);
  const Vector3d B = v_[i + 1] / h - m_[i + 1] * (h / 6.0);
  out.v_eb_n = m_[i] * (a * a * a / (6.0 * h)) + m_[i + 1] * (b * b * b / (6.0 * h)) + A * a + B * b;
  out.a_eb_n = -m_[i] * (a * a / (2.0 * h)) + m_[i + 1] * (b * b / (2.0 * h)) - A + B;
  // Attitude: C_i exp(rho(s)), rho cubic Hermite with rho(0) = 0, rho(1) = delta,
  // rho'(0) = h w_i, rho'(1) = h J_r(delta)^-1 w_{i+1} (so the rate is continuous at the rows).
  if (b == 0.0) {
    out.C_b_n = C_[i];
    out.w_nb_b = w_[i];
    return out;
  }
  const double s = b / h;
  const Vector3d& d = delta_[i];
  const Vector3d m0 = h * w_[i];
  const Vector3d m1 = h * right_jacobian(d).partialPivLu().solve(w_[i + 1]);
  const double s2 = s * s, s3 = s2 * s;
  const Vector3d rho = (-2.0 * s3 + 3.0 * s2) * d + (s3 - 2.0 * s2 + s) * m0 + (s3 - s2) * m1;
  const Vector3d rho_s = (-6.0 * s2 + 6.0 * s) * d + (3.0 * s2 - 4.0 * s + 1.0) * m0 + (3.0 * s2 - 2.0 * s) * m1;
  out.C_b_n = C_[i] * nav::exp_so3(rho);
  out.w_nb_b = right_jacobian(rho) * rho_s / h;
  return out;
}

}  // namespace navmc::sim
