#include "sim/trajectory/truth.hpp"

#include "nav/core/rotation.hpp"

namespace navmc::sim {

namespace {
std::size_t ix(std::int64_t k) { return static_cast<std::size_t>(k); }
}  // namespace

Matrix3d Truth::C_b_e(std::int64_t k) const { return nav::quat_to_dcm(q_b_e[ix(k)]); }

nav::NavState Truth::state(std::int64_t k) const {
  nav::NavState s;
  s.r_eb_e = r_eb_e[ix(k)];
  s.v_eb_e = v_eb_e[ix(k)];
  s.C_b_e = C_b_e(k);
  return s;
}

nav::ImuIncrement Truth::increment(std::int64_t k) const {
  nav::ImuIncrement inc;
  inc.dtheta_ib_b = dtheta_ib_b[ix(k)];
  inc.dv_ib_b = dv_ib_b[ix(k)];
  return inc;
}

nav::Geodetic Truth::geodetic(std::int64_t k) const { return nav::ecef_to_geodetic(r_eb_e[ix(k)]); }

Vector3d Truth::v_eb_n(std::int64_t k) const {
  const nav::Geodetic p = geodetic(k);
  return nav::C_e_n(p.latitude, p.longitude) * v_eb_e[ix(k)];
}

Matrix3d Truth::C_b_n(std::int64_t k) const {
  const nav::Geodetic p = geodetic(k);
  return nav::C_e_n(p.latitude, p.longitude) * C_b_e(k);
}

Vector3d Truth::euler(std::int64_t k) const { return nav::dcm_to_euler(C_b_n(k)); }

std::size_t Truth::memory_bytes() const {
  const std::size_t v3 = sizeof(Vector3d);
  return v3 * (r_eb_e.capacity() + v_eb_e.capacity() + f_ib_b.capacity() + w_ib_b.capacity() +
               dtheta_ib_b.capacity() + dv_ib_b.capacity()) +
         sizeof(Eigen::Quaterniond) * q_b_e.capacity();
}

}  // namespace navmc::sim
