// Line of sight, elevation/azimuth and DOP (nav/gnss/geometry.hpp) against
// hand-built geometries: NED axes written out by hand at chosen points,
// elevations from plane trigonometry, DOPs from closed forms derived below
// and from a direct inverse of the square H of four satellites.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "nav/core/constants.hpp"
#include "nav/core/earth.hpp"
#include "nav/gnss/geometry.hpp"

namespace navmc::nav {
namespace {

using units::deg;
constexpr double kPi = std::numbers::pi;
constexpr double kAngleTol = 1e-12;  // [rad]: a few ulps of asin/atan2 of unit vectors

// NED unit vector of a direction at elevation el, azimuth az (by definition).
Vector3d ned(double el, double az) { return {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), -std::sin(el)}; }

// ---------------------------------------------------------------- line of sight

TEST(LineOfSight, UnitVectorFromAntennaToSatellite) {
  const Vector3d r_ea_e(1.0e6, -2.0e6, 3.0e6);
  const Vector3d r_es_e(1.0e6 + 3.0e6, -2.0e6, 3.0e6 + 4.0e6);  // offset (3, 0, 4) e6: a 3-4-5 triangle
  const Vector3d u = line_of_sight(r_ea_e, r_es_e);
  EXPECT_NEAR(u.x(), 0.6, 1e-15);
  EXPECT_NEAR(u.y(), 0.0, 1e-15);
  EXPECT_NEAR(u.z(), 0.8, 1e-15);
  EXPECT_THROW(line_of_sight(r_ea_e, r_ea_e), std::invalid_argument);
}

// ---------------------------------------------------------------- elevation and azimuth

// On the equator at longitude 0 the NED axes are, by inspection,
// N = +z, E = +y, D = -x (up = +x).
TEST(ElevationAzimuth, EquatorLongitudeZero) {
  const Vector3d r_ea_e(wgs84::R0, 0.0, 0.0);
  const double d = 2.0e7;
  struct Case {
    Vector3d dir_e;
    double el, az;
  };
  const double s2 = std::sqrt(0.5);
  const Case cases[] = {
      {Vector3d(0, 0, 1), 0.0, 0.0},                                                    // due north, horizon
      {Vector3d(s2, 0, s2), 45 * deg, 0.0},                                             // north, 45 deg up
      {Vector3d(s2, s2, 0), 45 * deg, 90 * deg},                                        // east, 45 deg up
      {Vector3d(0, -1, 0), 0.0, 270 * deg},                                             // due west
      {Vector3d(0, 0, -1), 0.0, 180 * deg},                                             // due south
      {Vector3d(1, -1, -1) / std::sqrt(3.0), std::asin(1 / std::sqrt(3.0)), 225 * deg}  // south-west, up 35.26 deg
  };
  for (const Case& c : cases) {
    const ElevationAzimuth ea = elevation_azimuth(r_ea_e, r_ea_e + d * c.dir_e);
    EXPECT_NEAR(ea.elevation, c.el, kAngleTol);
    EXPECT_NEAR(ea.azimuth, c.az, kAngleTol);
  }
  EXPECT_NEAR(elevation_azimuth(r_ea_e, r_ea_e + d * Vector3d::UnitX()).elevation, 90 * deg, kAngleTol);
  EXPECT_NEAR(elevation_azimuth(r_ea_e, r_ea_e - d * Vector3d::UnitX()).elevation, -90 * deg, kAngleTol);
}

// At L = 45 deg, lambda = 90 deg, by hand: up = (cos L cos l, cos L sin l, sin L)
// = (0, c, c), north = (-sin L cos l, -sin L sin l, cos L) = (0, -c, c),
// east = (-sin l, cos l, 0) = (-1, 0, 0), c = sqrt(1/2). Up is the ellipsoid
// normal (geodetic latitude), so the antenna is put on the ellipsoid.
TEST(ElevationAzimuth, MidLatitude) {
  const Vector3d r_ea_e = geodetic_to_ecef({45 * deg, 90 * deg, 0.0});
  const double c = std::sqrt(0.5);
  const Vector3d up(0, c, c), north(0, -c, c), east(-1, 0, 0);
  const double d = 2.2e7;
  EXPECT_NEAR(elevation_azimuth(r_ea_e, r_ea_e + d * up).elevation, 90 * deg, 1e-9);
  struct Case {
    double el, az;
  };
  for (const Case k : {Case{30 * deg, 0.0}, Case{60 * deg, 90 * deg}, Case{0.0, 270 * deg}, Case{10 * deg, 135 * deg},
                       Case{75 * deg, 300 * deg}}) {
    const Vector3d dir = std::cos(k.el) * (std::cos(k.az) * north + std::sin(k.az) * east) + std::sin(k.el) * up;
    const ElevationAzimuth ea = elevation_azimuth(r_ea_e, r_ea_e + d * dir);
    EXPECT_NEAR(ea.elevation, k.el, kAngleTol);
    EXPECT_NEAR(ea.azimuth, k.az, kAngleTol);
  }
}

// A satellite at GPS radius in the equatorial plane, geocentric angle beta east
// of an equatorial antenna: plane trigonometry gives
// tan(el) = (r_s cos beta - R0) / (r_s sin beta), azimuth 90 deg.
TEST(ElevationAzimuth, SatelliteOverTheEquator) {
  const double r_s = 26561750.0;
  const Vector3d r_ea_e(wgs84::R0, 0.0, 0.0);
  for (const double beta : {5 * deg, 20 * deg, 50 * deg}) {
    const Vector3d r_es_e(r_s * std::cos(beta), r_s * std::sin(beta), 0.0);
    const ElevationAzimuth ea = elevation_azimuth(r_ea_e, r_es_e);
    EXPECT_NEAR(ea.elevation, std::atan2(r_s * std::cos(beta) - wgs84::R0, r_s * std::sin(beta)), kAngleTol);
    EXPECT_NEAR(ea.azimuth, 90 * deg, kAngleTol);
  }
}

// ---------------------------------------------------------------- DOP

// DOP from a direct inverse of the square H (four satellites), independent of
// the H^T H accumulation: Q = (H^T H)^-1 = H^-1 H^-T.
Dop direct_dop(const std::array<Vector3d, 4>& u_n) {
  Eigen::Matrix4d H;
  for (int j = 0; j < 4; ++j) H.row(j) << -u_n[j].x(), -u_n[j].y(), -u_n[j].z(), 1.0;
  const Eigen::Matrix4d Hi = H.inverse();
  const Eigen::Matrix4d Q = Hi * Hi.transpose();
  return {std::sqrt(Q.trace()), std::sqrt(Q(0, 0) + Q(1, 1) + Q(2, 2)), std::sqrt(Q(0, 0) + Q(1, 1)), std::sqrt(Q(2, 2)),
          std::sqrt(Q(3, 3))};
}

void expect_dop_near(const Dop& a, const Dop& b, double rel) {
  EXPECT_NEAR(a.gdop, b.gdop, rel * b.gdop);
  EXPECT_NEAR(a.pdop, b.pdop, rel * b.pdop);
  EXPECT_NEAR(a.hdop, b.hdop, rel * b.hdop);
  EXPECT_NEAR(a.vdop, b.vdop, rel * b.vdop);
  EXPECT_NEAR(a.tdop, b.tdop, rel * b.tdop);
}

bool all_nan(const Dop& d) {
  return std::isnan(d.gdop) && std::isnan(d.pdop) && std::isnan(d.hdop) && std::isnan(d.vdop) && std::isnan(d.tdop);
}

// One satellite at zenith, n satellites at elevation E and equally spaced
// azimuths (n >= 3, any rotation az0). Rows of H: zenith [0, 0, 1, 1],
// others [-cE cos a, -cE sin a, sE, 1]. Since sum cos a = sum sin a =
// sum cos a sin a = 0 and sum cos^2 a = sum sin^2 a = n/2, H^T H is block
// diagonal: horizontal block (n/2) cE^2 I, vertical/clock block
//   [1 + n sE^2, 1 + n sE; 1 + n sE, n + 1],  det = n (1 - sE)^2.
// Hence Q_NN = Q_EE = 2 / (n cE^2), and from the 2x2 inverse
//   HDOP = 2 / (sqrt(n) cE),  VDOP = sqrt((n + 1) / (n (1 - sE)^2)),
//   TDOP = sqrt((1 + n sE^2) / (n (1 - sE)^2)).
// n = 3: HDOP = 2 / (sqrt(3) cE), VDOP = 2 / (sqrt(3) (1 - sE)).
// n = 4: HDOP = 1 / cE,          VDOP = sqrt(5) / (2 (1 - sE)).
Dop closed_form_zenith_plus_ring(int n, double E) {
  const double c = std::cos(E), s = std::sin(E);
  const double qh = 2.0 / (n * c * c);
  const double qv = (n + 1.0) / (n * (1.0 - s) * (1.0 - s));
  const double qt = (1.0 + n * s * s) / (n * (1.0 - s) * (1.0 - s));
  return {std::sqrt(2 * qh + qv + qt), std::sqrt(2 * qh + qv), std::sqrt(2 * qh), std::sqrt(qv), std::sqrt(qt)};
}

TEST(Dop, ZenithPlusThreeAt120DegreesClosedForm) {
  for (const double E : {5 * deg, 15 * deg, 30 * deg, 45 * deg, 70 * deg}) {
    const double az0 = 17 * deg;  // the closed form does not depend on the ring's rotation
    const std::array<Vector3d, 4> u = {ned(90 * deg, 0.0), ned(E, az0), ned(E, az0 + 120 * deg), ned(E, az0 + 240 * deg)};
    const Dop d = dop_ned(u);
    const Dop closed = closed_form_zenith_plus_ring(3, E);
    // The n = 3 forms written out, as a check of the general expression.
    EXPECT_NEAR(closed.hdop, 2.0 / (std::sqrt(3.0) * std::cos(E)), 1e-14);
    EXPECT_NEAR(closed.vdop, 2.0 / (std::sqrt(3.0) * (1.0 - std::sin(E))), 1e-12);
    expect_dop_near(d, closed, 1e-10);
    expect_dop_near(d, direct_dop(u), 1e-10);
  }
}

TEST(Dop, ZenithPlusFourAt90DegreesClosedForm) {
  for (const double E : {10 * deg, 35 * deg, 60 * deg}) {
    const std::array<Vector3d, 5> u = {ned(E, 0.0), ned(E, 90 * deg), ned(E, 180 * deg), ned(E, 270 * deg),
                                       ned(90 * deg, 0.0)};
    const Dop d = dop_ned(u);
    EXPECT_NEAR(d.hdop, 1.0 / std::cos(E), 1e-10);
    EXPECT_NEAR(d.vdop, std::sqrt(5.0) / (2.0 * (1.0 - std::sin(E))), 1e-10);
    expect_dop_near(d, closed_form_zenith_plus_ring(4, E), 1e-10);
  }
}

TEST(Dop, IrregularFourSatellitesMatchDirectInverse) {
  const std::array<Vector3d, 4> u = {ned(12 * deg, 31 * deg), ned(48 * deg, 140 * deg), ned(27 * deg, 255 * deg),
                                     ned(71 * deg, 333 * deg)};
  expect_dop_near(dop_ned(u), direct_dop(u), 1e-10);
}

// Adding a satellite adds h h^T >= 0 to H^T H, so no DOP can grow.
TEST(Dop, AddingASatelliteNeverIncreasesDop) {
  const std::array<Vector3d, 8> u = {ned(12 * deg, 31 * deg),  ned(48 * deg, 140 * deg), ned(27 * deg, 255 * deg),
                                     ned(71 * deg, 333 * deg), ned(15 * deg, 190 * deg), ned(33 * deg, 80 * deg),
                                     ned(55 * deg, 10 * deg),  ned(20 * deg, 300 * deg)};
  Dop prev = dop_ned(std::span<const Vector3d>(u.data(), 4));
  for (std::size_t n = 5; n <= u.size(); ++n) {
    const Dop d = dop_ned(std::span<const Vector3d>(u.data(), n));
    const double slack = 1e-12;
    EXPECT_LE(d.gdop, prev.gdop + slack);
    EXPECT_LE(d.pdop, prev.pdop + slack);
    EXPECT_LE(d.hdop, prev.hdop + slack);
    EXPECT_LE(d.vdop, prev.vdop + slack);
    EXPECT_LE(d.tdop, prev.tdop + slack);
    prev = d;
  }
}

TEST(Dop, UndefinedGeometriesGiveNaN) {
  const std::array<Vector3d, 3> three = {ned(90 * deg, 0.0), ned(30 * deg, 0.0), ned(30 * deg, 120 * deg)};
  EXPECT_TRUE(all_nan(dop_ned(three)));
  EXPECT_TRUE(all_nan(dop_ned(std::span<const Vector3d>())));
  // All satellites on one elevation cone: the D column of H is sin(E) times
  // the clock column, so H^T H is singular.
  std::array<Vector3d, 6> cone;
  for (int j = 0; j < 6; ++j) cone[static_cast<std::size_t>(j)] = ned(40 * deg, j * 60 * deg);
  EXPECT_TRUE(all_nan(dop_ned(cone)));
}

// dop() resolves ECEF lines of sight in NED itself: at the equator / longitude
// 0 antenna (N = +z, E = +y, D = -x), satellites placed along hand-written
// directions give the same DOP as dop_ned of those directions.
TEST(Dop, FromSatelliteSetMatchesNed) {
  const Vector3d r_ea_e(wgs84::R0, 0.0, 0.0);
  const std::array<Vector3d, 5> u_n = {ned(90 * deg, 0.0), ned(20 * deg, 10 * deg), ned(35 * deg, 130 * deg),
                                       ned(15 * deg, 250 * deg), ned(50 * deg, 300 * deg)};
  SatelliteSet set;
  for (std::size_t j = 0; j < u_n.size(); ++j) {
    const Vector3d u_e(-u_n[j].z(), u_n[j].y(), u_n[j].x());  // (x, y, z) = (-D, E, N)
    set.sat[j].id = static_cast<int>(j) + 1;
    set.sat[j].r_es_e = r_ea_e + 2.3e7 * u_e;
  }
  set.count = static_cast<int>(u_n.size());
  expect_dop_near(dop(r_ea_e, set), dop_ned(u_n), 1e-9);
  set.count = 3;
  EXPECT_TRUE(all_nan(dop(r_ea_e, set)));
  set.count = kMaxSatellites + 1;
  EXPECT_THROW(dop(r_ea_e, set), std::invalid_argument);
}

}  // namespace
}  // namespace navmc::nav
