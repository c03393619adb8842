#include "nav/gnss/loosely_coupled.hpp"

#include "nav/core/earth.hpp"
#include "nav/core/rotation.hpp"
#include "nav/ins/error_model.hpp"

namespace navmc::nav {

Vector3d antenna_position(const NavState& s, const Vector3d& l_ba_b) { return s.r_eb_e + s.C_b_e * l_ba_b; }

Vector3d antenna_velocity(const NavState& s, const Vector3d& w_ib_b, const Vector3d& l_ba_b) {
  const Vector3d l_e = s.C_b_e * l_ba_b;
  return s.v_eb_e + s.C_b_e * w_ib_b.cross(l_ba_b) - omega_ie_e().cross(l_e);  // Groves 14.3.1
}

template <int N>
LinearMeasurement<3, N> position_measurement(const NavState& ins, const Vector3d& l_ba_b, const Vector3d& r_ea_e,
                                             const Matrix3d& R_e) {
  LinearMeasurement<3, N> m;
  m.z = r_ea_e - antenna_position(ins, l_ba_b);  // z_r = r_GNSS - r^ - C^ l
  m.H.setZero();
  m.H.template block<3, 3>(0, ix::att) = skew(ins.C_b_e * l_ba_b);  // [(C^ l) x]
  m.H.template block<3, 3>(0, ix::pos) = -Matrix3d::Identity();
  m.R = R_e;
  return m;
}

template <int N>
LinearMeasurement<6, N> position_velocity_measurement(const NavState& ins, const Vector3d& w_ib_b,
                                                      const Vector3d& f_ib_b, const Matrix3d& A_g,
                                                      const Vector3d& l_ba_b, const Vector3d& r_ea_e,
                                                      const Vector3d& v_ea_e, const Eigen::Matrix<double, 6, 6>& R_e,
                                                      const StateLayout& L) {
  require_fits(L, N, "position_velocity_measurement");
  LinearMeasurement<6, N> m;
  const Vector3d l_e = ins.C_b_e * l_ba_b;
  const Vector3d wl_e = ins.C_b_e * w_ib_b.cross(l_ba_b);
  m.z.template head<3>() = r_ea_e - ins.r_eb_e - l_e;
  m.z.template tail<3>() = v_ea_e - ins.v_eb_e - wl_e + omega_ie_e().cross(l_e);
  m.H.setZero();
  m.H.template block<3, 3>(0, ix::att) = skew(l_e);
  m.H.template block<3, 3>(0, ix::pos) = -Matrix3d::Identity();
  m.H.template block<3, 3>(3, ix::att) = skew(wl_e) - Omega_ie_e() * skew(l_e);
  m.H.template block<3, 3>(3, ix::vel) = -Matrix3d::Identity();
  // Gyro states: + C^ [l x] A_g F_xg(w^, f^)
  const Matrix3d Cl = ins.C_b_e * skew(l_ba_b);
  for_each_gyro_column(L, A_g, w_ib_b, f_ib_b,
                       [&](int at, const Vector3d& c) { m.H.template block<3, 1>(3, at) = Cl * c; });
  m.R = R_e;
  return m;
}

#define NAVMC_LOOSELY_COUPLED_INSTANTIATE(N)                                                                     \
  template LinearMeasurement<3, N> position_measurement<N>(const NavState&, const Vector3d&, const Vector3d&,  \
                                                           const Matrix3d&);                                   \
  template LinearMeasurement<6, N> position_velocity_measurement<N>(                                           \
      const NavState&, const Vector3d&, const Vector3d&, const Matrix3d&, const Vector3d&, const Vector3d&,    \
      const Vector3d&, const Eigen::Matrix<double, 6, 6>&, const StateLayout&);
NAVMC_FOR_EACH_STATE_CAPACITY(NAVMC_LOOSELY_COUPLED_INSTANTIATE)
#undef NAVMC_LOOSELY_COUPLED_INSTANTIATE

}  // namespace navmc::nav
