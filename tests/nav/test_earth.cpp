// WGS-84 geometry and gravity against published values (docs/CHECK_VALUES.md) and
// an independent finite-difference gradient of the gravity potential.
#include <gtest/gtest.h>

#include <cmath>

#include "nav/core/constants.hpp"
#include "nav/core/earth.hpp"

using namespace navmc::nav;
constexpr double deg = units::deg;

TEST(Earth, GeodeticEcefRoundTrip) {
  for (double lat : {-90.0, -89.9999, -45.0, 0.0, 1e-9, 30.0, 51.0, 89.99999, 90.0})
    for (double lon : {-180.0, -179.999999, 0.0, 7.0, 179.999999, 180.0})
      for (double h : {-1000.0, 0.0, 300.0, 1e6}) {
        const Geodetic p{lat * deg, lon * deg, h};
        const Vector3d r = geodetic_to_ecef(p);
        const Geodetic q = ecef_to_geodetic(r);
        const Vector3d r2 = geodetic_to_ecef(q);
        EXPECT_LT((r2 - r).norm(), 1e-3);
        EXPECT_NEAR(q.height, h, 1e-3);
        EXPECT_NEAR(q.latitude, p.latitude, 1e-12) << lat << " " << lon << " " << h;
        if (std::abs(lat) < 90.0) {
          const double dlon = std::remainder(q.longitude - p.longitude, 2 * units::pi);
          EXPECT_LT(std::abs(dlon) * std::cos(p.latitude), 1e-12);
        }
      }
}

TEST(Earth, EcefOfKnownPoints) {
  // docs/CHECK_VALUES.md gravity table, position column
  EXPECT_LT((geodetic_to_ecef({45 * deg, 0, 0}) - Vector3d(4517590.8788, 0, 4487348.4089)).norm(), 1e-3);
  EXPECT_LT((geodetic_to_ecef({90 * deg, 0, 0}) - Vector3d(0, 0, 6356752.3142)).norm(), 1e-3);
  EXPECT_LT((geodetic_to_ecef({-30 * deg, 30 * deg, 500}) - Vector3d(4787985.6883, 2764344.8260, -3170623.7354)).norm(),
            1e-3);
}

TEST(Earth, RadiiAt45Degrees) {
  EXPECT_NEAR(meridian_radius(45 * deg), 6367381.816, 1e-3);
  EXPECT_NEAR(transverse_radius(45 * deg), 6388838.290, 1e-3);
  EXPECT_NEAR(geocentric_surface_radius(45 * deg), 6367489.544, 1e-3);
}

TEST(Earth, NedFrameAxes) {
  const double L = 45 * deg, lon = 7 * deg;
  const Matrix3d C = C_e_n(L, lon);
  EXPECT_LT((C * C.transpose() - Matrix3d::Identity()).norm(), 1e-15);
  // Down points opposite to the ellipsoid normal: r moves along -down with height.
  const Vector3d dr = geodetic_to_ecef({L, lon, 1.0}) - geodetic_to_ecef({L, lon, 0.0});
  EXPECT_LT((C * dr - Vector3d(0, 0, -1)).norm(), 1e-9);
  // North: increasing latitude.
  const Vector3d dn = geodetic_to_ecef({L + 1e-7, lon, 0.0}) - geodetic_to_ecef({L, lon, 0.0});
  EXPECT_LT((C * dn.normalized() - Vector3d(1, 0, 0)).norm(), 1e-6);
}

TEST(Earth, SurfaceGravityMatchesWgs84NormalGravity) {
  // Published WGS-84 normal gravity: 9.7803253 equator, 9.8321849 poles; the
  // J2 model truncation is about 4e-5 (equator) and 1.2e-4 (poles).
  EXPECT_NEAR(gravity_ecef(geodetic_to_ecef({0, 0, 0})).norm(), 9.7803253, 2e-4);
  EXPECT_NEAR(gravity_ecef(geodetic_to_ecef({90 * deg, 0, 0})).norm(), 9.8321849, 2e-4);
  EXPECT_NEAR(somigliana_gravity(0.0), 9.7803253359, 1e-9);
  EXPECT_NEAR(somigliana_gravity(90 * deg), 9.8321849378, 1e-7);
}

TEST(Earth, GravityTableOfCheckValues) {
  struct Row {
    double lat, lon, h, gx, gy, gz;
  };
  const Row rows[] = {{0, 0, 0, -9.78028161, 0, 0},
                      {45, 0, 0, -6.93405298, 0, -6.93407266},
                      {45, 0, 1000, -6.93186587, 0, -6.93189704},
                      {51, 0, 10, -6.17461022, 0, -7.62506375},
                      {90, 0, 0, 0, 0, -9.83206693},
                      {-30, 30, 500, -7.34381539, -4.23995379, 4.89584403},
                      {45, 45, 10000, -4.88768326, -4.88768326, -6.91236249}};
  for (const Row& w : rows) {
    const Vector3d g = gravity_ecef(geodetic_to_ecef({w.lat * deg, w.lon * deg, w.h}));
    EXPECT_LT((g - Vector3d(w.gx, w.gy, w.gz)).norm(), 2e-8) << w.lat << " " << w.lon;
  }
}

namespace {
// Independent potential: point mass + J2 (Groves 2.131 with the J2 term) + centrifugal.
double potential(const Vector3d& r) {
  const double R = r.norm();
  const double s = r.z() / R;
  const double V = wgs84::mu / R * (1.0 - wgs84::J2 * std::pow(wgs84::R0 / R, 2) * 0.5 * (3 * s * s - 1));
  return V + 0.5 * wgs84::omega_ie * wgs84::omega_ie * (r.x() * r.x() + r.y() * r.y());
}
}  // namespace

TEST(Earth, GravityIsGradientOfPotential) {
  for (const Geodetic& p : {Geodetic{45 * deg, 10 * deg, 100}, Geodetic{-70 * deg, 200 * deg, 5000},
                            Geodetic{5 * deg, -60 * deg, 0}}) {
    const Vector3d r = geodetic_to_ecef(p);
    Vector3d grad;
    const double h = 10.0;
    for (int j = 0; j < 3; ++j) {
      Vector3d d = Vector3d::Zero();
      d(j) = h;
      grad(j) = (potential(r + d) - potential(r - d)) / (2 * h);
    }
    EXPECT_LT((gravity_ecef(r) - grad).norm(), 1e-6);
  }
}

TEST(Earth, GravityGradientAt45Degrees) {
  // docs/CHECK_VALUES.md: exact gradient in NED at 45 deg about diag(-1.5401e-6, -1.5349e-6, +3.0856e-6).
  const Matrix3d C = C_e_n(45 * deg, 0);
  const Matrix3d G_n = C * gravity_gradient_ecef(geodetic_to_ecef({45 * deg, 0, 0})) * C.transpose();
  EXPECT_NEAR(G_n(0, 0), -1.5401e-6, 2e-10);
  EXPECT_NEAR(G_n(1, 1), -1.5349e-6, 2e-10);
  EXPECT_NEAR(G_n(2, 2), 3.0856e-6, 2e-10);
}
