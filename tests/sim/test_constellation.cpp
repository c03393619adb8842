// GNSS constellations (sim/gnss/constellation.hpp) and visibility
// (sim/gnss/visibility.hpp), against expectations built independently here:
// Groves' (8.14)-(8.19) re-evaluated with rotation matrices from the constants
// written out below, central differences of positions (with a derived
// truncation bound), orbital mechanics (period, vis-viva, perigee and apogee
// radii, Kepler's equation solved by bisection), a hand-written YUMA file,
// and canyon thresholds from plane trigonometry.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "nav/core/earth.hpp"
#include "nav/gnss/geometry.hpp"
#include "sim/gnss/constellation.hpp"
#include "sim/gnss/visibility.hpp"

// ---------------------------------------------------------------------------
// Allocation counter (one per executable): tests/support/allocation_counter.hpp.
#include "support/allocation_counter.hpp"

namespace navmc::sim {
namespace {

using Eigen::AngleAxisd;
using Eigen::Vector3d;

// Constants written out from the sources (WGS-84 / IS-GPS-200 mu and Earth
// rate; Groves' constellation radius and inclination), not taken from the library.
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
constexpr double kMu = 3.986004418e14;   // [m^3/s^2]
constexpr double kWie = 7.292115e-5;     // [rad/s]
constexpr double kRadius = 26561750.0;   // [m]
constexpr double kIncl = 55.0 * kDeg;    // [rad]
const double kWis = std::sqrt(kMu / (kRadius * kRadius * kRadius));  // [rad/s]

Vector3d Rz_Rx(double Omega, double i, const Vector3d& p) {
  return AngleAxisd(Omega, Vector3d::UnitZ()) * (AngleAxisd(i, Vector3d::UnitX()) * p);
}

// Groves (8.14)-(8.19): r = R3(Omega) R1(i) [r cos u, r sin u, 0], composed as
// rotations rather than his expanded (8.19).
Vector3d nominal_by_rotation(int j, double t, double dt0, double dlambda0) {
  const double tc = t + dt0;
  const double u = 2.0 * kPi * (j - 1) / 30.0 + kWis * tc;
  const double Omega = kPi * (j % 6) / 3.0 + dlambda0 - kWie * tc;
  return Rz_Rx(Omega, kIncl, Vector3d(kRadius * std::cos(u), kRadius * std::sin(u), 0.0));
}

// Inertial frame that coincides with ECEF at t = 0: r_i = R3(w_ie t) r_e.
Vector3d to_inertial(double t, const Vector3d& r_e) { return AngleAxisd(kWie * t, Vector3d::UnitZ()) * r_e; }

// Bound on the central-difference error |(r(t+h) - r(t-h)) / 2h - v| of an
// orbit seen in ECEF: truncation h^2/6 |r_e'''| plus rounding ~ eps |r| / h.
// r_e = R3(-w_ie t) r_i, so |r_e'''| <= |r_i'''| + 3 w_ie |r_i''| + 3 w_ie^2 |v_i| + w_ie^3 |r_i|,
// with Kepler motion r_i'' = -mu r / |r|^3 and
// |r_i'''| = |mu (v / r^3 - 3 r (r.v) / r^5)| <= 4 mu |v| / r^3. Worst case:
// smallest radius r_min with largest speed v_max and the largest radius r_max.
double central_difference_bound(double r_min, double r_max, double v_max, double h) {
  const double r3 = r_min * r_min * r_min;
  const double jerk = 4.0 * kMu * v_max / r3 + 3.0 * kWie * kMu / (r_min * r_min) + 3.0 * kWie * kWie * v_max +
                      kWie * kWie * kWie * r_max;
  return h * h / 6.0 * jerk + 8.0 * std::numeric_limits<double>::epsilon() * r_max / h;
}

// ================================================================ nominal

TEST(NominalConstellation, PositionsMatchGrovesEquations) {
  struct Offsets {
    double dt0, dlambda0;
  };
  for (const Offsets o : {Offsets{0.0, 0.0}, Offsets{500.0, 0.3}, Offsets{-7200.0, -1.1}}) {
    const Constellation c = nominal_constellation(o.dt0, o.dlambda0);
    EXPECT_EQ(c.kind, Constellation::Kind::nominal);
    for (const double t : {0.0, 1234.5, 43200.0, 86400.0}) {
      nav::SatelliteSet set;
      satellites_at(c, t, set);
      ASSERT_EQ(set.count, 30);
      for (int j = 1; j <= 30; ++j) {
        const nav::SatelliteState& s = set.sat[static_cast<std::size_t>(j - 1)];
        EXPECT_EQ(s.id, j);
        // Two orderings of the same products: agreement to 1e-12 relative
        // (27 um) leaves room for the rounding of angles of up to ~20 rad.
        EXPECT_LT((s.r_es_e - nominal_by_rotation(j, t, o.dt0, o.dlambda0)).norm(), 1e-12 * kRadius)
            << "satellite " << j << " t " << t;
        EXPECT_NEAR(s.r_es_e.norm(), kRadius, 1e-12 * kRadius);
      }
    }
  }
}

// A longitude offset turns the whole constellation about the polar axis; a
// time offset shifts it in time.
TEST(NominalConstellation, OffsetsRotateAndShift) {
  nav::SatelliteSet a, b, c;
  satellites_at(nominal_constellation(0.0, 0.0), 3000.0, a);
  satellites_at(nominal_constellation(0.0, 0.7), 3000.0, b);
  satellites_at(nominal_constellation(1000.0, 0.0), 2000.0, c);
  for (int j = 0; j < 30; ++j) {
    const auto k = static_cast<std::size_t>(j);
    EXPECT_LT((b.sat[k].r_es_e - AngleAxisd(0.7, Vector3d::UnitZ()) * a.sat[k].r_es_e).norm(), 1e-6);
    EXPECT_LT((b.sat[k].v_es_e - AngleAxisd(0.7, Vector3d::UnitZ()) * a.sat[k].v_es_e).norm(), 1e-9);
    EXPECT_LT((c.sat[k].r_es_e - a.sat[k].r_es_e).norm(), 1e-6);
  }
}

TEST(NominalConstellation, VelocityIsTheDerivativeOfPosition) {
  const Constellation c = nominal_constellation(0.0, 0.2);
  const double h = 1.0;  // [s]
  const double v_i = kRadius * kWis;
  // Circular: r_min = r_max = r, inertial speed r w_is.
  const double tol = central_difference_bound(kRadius, kRadius, v_i, h);
  EXPECT_LT(tol, 1e-4);  // ~5e-5 m/s: a meaningful check on ~3.9 km/s
  nav::SatelliteSet m, p, s;
  for (const double t : {0.0, 5000.0, 40000.0}) {
    satellites_at(c, t - h, m);
    satellites_at(c, t + h, p);
    satellites_at(c, t, s);
    for (int j = 0; j < 30; ++j) {
      const auto k = static_cast<std::size_t>(j);
      const Vector3d cd = (p.sat[k].r_es_e - m.sat[k].r_es_e) / (2.0 * h);
      EXPECT_LT((cd - s.sat[k].v_es_e).norm(), tol) << "satellite " << j + 1 << " t " << t;
      // Inertial velocity v_e + w_ie x r_e: speed r w_is, perpendicular to r.
      const Vector3d v_inertial = s.sat[k].v_es_e + Vector3d(0, 0, kWie).cross(s.sat[k].r_es_e);
      EXPECT_NEAR(v_inertial.norm(), v_i, 1e-9 * v_i);
      EXPECT_NEAR(v_inertial.dot(s.sat[k].r_es_e) / (v_i * kRadius), 0.0, 1e-12);
    }
  }
}

TEST(NominalConstellation, OrbitalPeriodInInertialSpace) {
  const double T = 2.0 * kPi / kWis;  // ~11 h 58 min
  EXPECT_NEAR(T, 43082.0, 1.0);       // half a sidereal day (GPS repeat geometry)
  const Constellation c = nominal_constellation(0.0, 0.0);
  nav::SatelliteSet a, b, half;
  for (const double t : {0.0, 5000.0}) {
    satellites_at(c, t, a);
    satellites_at(c, t + T, b);
    satellites_at(c, t + 0.5 * T, half);
    for (int j = 0; j < 30; ++j) {
      const auto k = static_cast<std::size_t>(j);
      const Vector3d ra = to_inertial(t, a.sat[k].r_es_e);
      // 1e-5 m: angles of ~10 rad rounded to 1e-15 relative, times r.
      EXPECT_LT((to_inertial(t + T, b.sat[k].r_es_e) - ra).norm(), 1e-5);
      // After half a period the satellite is on the far side of its orbit.
      EXPECT_LT((to_inertial(t + 0.5 * T, half.sat[k].r_es_e) + ra).norm(), 1e-5);
    }
  }
}

TEST(NominalConstellation, SixPlanesOfFive) {
  // Satellites j and j + 6 share a plane: their inertial angular momenta are parallel.
  nav::SatelliteSet s;
  satellites_at(nominal_constellation(), 0.0, s);
  auto normal = [&](int j) {
    const nav::SatelliteState& x = s.sat[static_cast<std::size_t>(j - 1)];
    const Vector3d v_i = x.v_es_e + Vector3d(0, 0, kWie).cross(x.r_es_e);
    return x.r_es_e.cross(v_i).normalized();
  };
  for (int j = 1; j <= 30; ++j) {
    EXPECT_NEAR(std::acos(std::clamp(normal(j).z(), -1.0, 1.0)), kIncl, 1e-12);
    if (j + 6 <= 30) {
      EXPECT_NEAR(normal(j).dot(normal(j + 6)), 1.0, 1e-12);
    }
    if (j + 1 <= 30) {
      EXPECT_LT(normal(j).dot(normal(j + 1)), 0.99);
    }
  }
}

// ================================================================ YUMA almanac

// Three satellites written from the format's description: PRN 01 circular
// (e = 0, omega + M0 = 0 so the argument of latitude is 0 at toa), PRN 05
// unhealthy, PRN 12 eccentric (e = 0.1, at perigee at its toa, which is 4096 s
// before the others').
const char* const kAlmanac = R"(******** Week 173 almanac for PRN-01 ********
ID:                         01
Health:                     000
Eccentricity:               0.0000000000E+000
Time of Applicability(s):  589824.0000
Orbital Inclination(rad):   0.9600000000
Rate of Right Ascen(r/s):  -0.8000000000E-008
SQRT(A)  (m 1/2):           5153.600000
Right Ascen at Week(rad):   0.1500000000E+001
Argument of Perigee(rad):   0.500000000
Mean Anom(rad):            -0.5000000000E+000
Af0(s):                     0.1000000000E-003
Af1(s/s):                  -0.3637978807E-011
week:                        173

******** Week 173 almanac for PRN-05 ********
ID:                         05
Health:                     063
Eccentricity:               0.5000000000E-002
Time of Applicability(s):  589824.0000
Orbital Inclination(rad):   0.9700000000
Rate of Right Ascen(r/s):  -0.7900000000E-008
SQRT(A)  (m 1/2):           5153.500000
Right Ascen at Week(rad):   0.3000000000E+000
Argument of Perigee(rad):   0.100000000
Mean Anom(rad):             0.2000000000E+001
Af0(s):                     0.0000000000E+000
Af1(s/s):                   0.0000000000E+000
week:                        173

******** Week 173 almanac for PRN-12 ********
ID:                         12
Health:                     000
Eccentricity:               0.1000000000E+000
Time of Applicability(s):  585728.0000
Orbital Inclination(rad):   0.9400000000
Rate of Right Ascen(r/s):  -0.7500000000E-008
SQRT(A)  (m 1/2):           5153.700000
Right Ascen at Week(rad):  -0.2000000000E+001
Argument of Perigee(rad):   1.200000000
Mean Anom(rad):             0.0000000000E+000
Af0(s):                    -0.2000000000E-004
Af1(s/s):                   0.0000000000E+000
week:                        173
)";

Constellation parse(const std::string& text, double time_offset = 0.0) {
  std::istringstream in(text);
  return parse_yuma_almanac(in, "almanac.alm", time_offset);
}

// 1-based number of the first line of `text` that contains `needle`.
int line_of(const std::string& text, const std::string& needle) {
  std::istringstream in(text);
  std::string l;
  for (int n = 1; std::getline(in, l); ++n)
    if (l.find(needle) != std::string::npos) return n;
  return -1;
}

std::string replace_line(const std::string& text, const std::string& old_line, const std::string& new_line) {
  std::string s = text;
  const std::size_t at = s.find(old_line);
  if (at == std::string::npos) throw std::logic_error("test: line not found: " + old_line);
  s.replace(at, old_line.size(), new_line);
  return s;
}

// The message of the std::invalid_argument that f throws ("" when none).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(YumaAlmanac, ParsesFieldsAndSkipsUnhealthy) {
  const Constellation c = parse(kAlmanac, 12.5);
  EXPECT_EQ(c.kind, Constellation::Kind::almanac);
  EXPECT_EQ(c.time_offset, 12.5);
  ASSERT_EQ(c.almanac.size(), 2u);  // PRN 05 (health 63) skipped
  const AlmanacRecord& a = c.almanac[0];
  EXPECT_EQ(a.prn, 1);
  EXPECT_EQ(a.health, 0);
  EXPECT_EQ(a.eccentricity, 0.0);
  EXPECT_EQ(a.toa, 589824.0);
  EXPECT_EQ(a.inclination, 0.96);
  EXPECT_EQ(a.right_ascension_rate, -0.8e-8);
  EXPECT_EQ(a.sqrt_a, 5153.6);
  EXPECT_EQ(a.right_ascension, 1.5);
  EXPECT_EQ(a.argument_of_perigee, 0.5);
  EXPECT_EQ(a.mean_anomaly, -0.5);
  EXPECT_EQ(a.af0, 1e-4);
  EXPECT_EQ(a.af1, -0.3637978807e-11);
  EXPECT_EQ(a.week, 173);
  const AlmanacRecord& b = c.almanac[1];
  EXPECT_EQ(b.prn, 12);
  EXPECT_EQ(b.eccentricity, 0.1);
  EXPECT_EQ(b.toa, 585728.0);
  EXPECT_EQ(b.right_ascension, -2.0);

  nav::SatelliteSet set;
  satellites_at(c, 0.0, set);
  ASSERT_EQ(set.count, 2);
  EXPECT_EQ(set.sat[0].id, 1);
  EXPECT_EQ(set.sat[1].id, 12);
}

TEST(YumaAlmanac, ReadsAFile) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "navmc_test_almanac_hA.alm";
  {
    std::ofstream out(path);
    out << kAlmanac;
  }
  const Constellation c = read_yuma_almanac(path.string());
  std::filesystem::remove(path);
  ASSERT_EQ(c.almanac.size(), 2u);
  EXPECT_EQ(c.almanac[1].prn, 12);
  const std::string err = error_of([] { read_yuma_almanac("/nonexistent/navmc.alm"); });
  EXPECT_NE(err.find("/nonexistent/navmc.alm"), std::string::npos) << err;
}

// Circular orbit, by hand. At toa (tk = 0): E = M = M0, nu = M0, Phi = omega +
// M0 = 0, Omega = Omega0 - w_ie toa, so r = A (cos Omega, sin Omega, 0). A
// quarter period later Phi = pi/2 and r = R3(Omega) [0, A cos i, A sin i].
TEST(YumaAlmanac, CircularOrbitByHand) {
  const double toa = 589824.0, A = 5153.6 * 5153.6, i0 = 0.96, Od = -0.8e-8;
  const double n = std::sqrt(kMu / (A * A * A));
  const Constellation c = parse(kAlmanac);
  nav::SatelliteSet set;

  satellites_at(c, 0.0, set);
  const double O0 = 1.5 - kWie * toa;
  const Vector3d r0(A * std::cos(O0), A * std::sin(O0), 0.0);
  EXPECT_LT((set.sat[0].r_es_e - r0).norm(), 1e-6);
  EXPECT_NEAR(set.sat[0].r_es_e.norm(), A, 1e-6);

  const double tq = 0.5 * kPi / n;
  satellites_at(c, tq, set);
  const double O1 = 1.5 + (Od - kWie) * tq - kWie * toa;
  const Vector3d r1(-A * std::cos(i0) * std::sin(O1), A * std::cos(i0) * std::cos(O1), A * std::sin(i0));
  EXPECT_LT((set.sat[0].r_es_e - r1).norm(), 1e-6);

  // Scenario time maps to toa + t + time_offset: an offset of 1000 s at t = tq - 1000.
  satellites_at(parse(kAlmanac, 1000.0), tq - 1000.0, set);
  EXPECT_LT((set.sat[0].r_es_e - r1).norm(), 1e-6);

  for (const double t : {-3000.0, 777.0, 20000.0, 90000.0}) {
    satellites_at(c, t, set);
    EXPECT_NEAR(set.sat[0].r_es_e.norm(), A, 1e-6);
  }
}

// Kepler's equation by bisection (independent of the Newton iteration).
double kepler_bisection(double M, double e) {
  M = std::remainder(M, 2.0 * kPi);
  double lo = -kPi, hi = kPi;  // E - e sin E - M is increasing
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (mid - e * std::sin(mid) - M > 0.0 ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

// Eccentric orbit: perigee radius A (1 - e) at its toa, apogee A (1 + e) half
// a period later; at any time r = A (1 - e cos E) along the direction of
// argument of latitude omega + nu, nu from tan(nu/2) = sqrt((1+e)/(1-e)) tan(E/2).
// PRN 12's toa is 4096 s before the almanac's epoch (PRN 01's toa): its
// perigee is at scenario time -4096 s.
TEST(YumaAlmanac, EccentricOrbitRadiiAndDirection) {
  const double toa = 585728.0, A = 5153.7 * 5153.7, e = 0.1, i0 = 0.94, Od = -0.75e-8, O0 = -2.0, w = 1.2;
  const double n = std::sqrt(kMu / (A * A * A));
  const Constellation c = parse(kAlmanac);
  nav::SatelliteSet set;
  satellites_at(c, -4096.0, set);
  const Vector3d perigee = Rz_Rx(O0 - kWie * toa, i0, A * (1 - e) * Vector3d(std::cos(w), std::sin(w), 0.0));
  EXPECT_LT((set.sat[1].r_es_e - perigee).norm(), 1e-6);
  satellites_at(c, -4096.0 + kPi / n, set);
  EXPECT_NEAR(set.sat[1].r_es_e.norm(), A * (1 + e), 1e-6);

  for (const double t : {-1000.0, 2500.0, 10000.0, 30000.0}) {
    const double tk = t + 4096.0;
    const double E = kepler_bisection(n * tk, e);
    const double nu = 2.0 * std::atan(std::sqrt((1 + e) / (1 - e)) * std::tan(0.5 * E));
    const double Omega = O0 + (Od - kWie) * tk - kWie * toa;
    const Vector3d expected = Rz_Rx(Omega, i0, A * (1 - e * std::cos(E)) * Vector3d(std::cos(w + nu), std::sin(w + nu), 0));
    satellites_at(c, t, set);
    // Bisection to ~1e-15 rad; 1e-6 m is 4e-14 of the radius.
    EXPECT_LT((set.sat[1].r_es_e - expected).norm(), 1e-6) << "t " << t;
  }
}

TEST(YumaAlmanac, KeplerNewtonMatchesBisection) {
  for (const double e : {0.0, 0.01, 0.1, 0.5, 0.9})
    for (const double M : {-3.0, -1.0, 0.0, 0.3, 2.0, 3.1, 10.0}) {
      const double E = eccentric_anomaly(M, e);
      EXPECT_NEAR(E - e * std::sin(E), std::remainder(M, 2.0 * kPi), 1e-13);
      EXPECT_NEAR(E, kepler_bisection(M, e), 1e-12);
    }
  EXPECT_THROW(eccentric_anomaly(0.0, 1.0), std::invalid_argument);
}

// Velocities against central differences (bound derived above, with the
// eccentric orbit's perigee radius and speed), and vis-viva in the frame that
// turns with the node (rate w_ie - Omegadot about z), where the orbit is a
// fixed Kepler ellipse: |v|^2 = mu (2 / r - 1 / A).
TEST(YumaAlmanac, VelocityIsTheDerivativeOfPosition) {
  const Constellation c = parse(kAlmanac);
  const double h = 0.5;  // [s]
  const double A_max = 5153.7 * 5153.7, e = 0.1;
  const double r_min = A_max * (1 - e), r_max = A_max * (1 + e);
  const double v_max = std::sqrt(kMu * (1 + e) / r_min);  // perigee speed
  const double tol = central_difference_bound(r_min, r_max, v_max, h);
  EXPECT_LT(tol, 1e-4);
  const double Od[2] = {-0.8e-8, -0.75e-8};
  const double A[2] = {5153.6 * 5153.6, A_max};
  nav::SatelliteSet m, p, s;
  for (const double t : {-4096.0, 0.0, 7000.0, 25000.0}) {
    satellites_at(c, t - h, m);
    satellites_at(c, t + h, p);
    satellites_at(c, t, s);
    for (std::size_t k = 0; k < 2; ++k) {
      const Vector3d cd = (p.sat[k].r_es_e - m.sat[k].r_es_e) / (2.0 * h);
      EXPECT_LT((cd - s.sat[k].v_es_e).norm(), tol) << "PRN " << s.sat[k].id << " t " << t;
      const Vector3d& r = s.sat[k].r_es_e;
      const Vector3d v_node = s.sat[k].v_es_e + Vector3d(0, 0, kWie - Od[k]).cross(r);
      EXPECT_NEAR(v_node.squaredNorm(), kMu * (2.0 / r.norm() - 1.0 / A[k]), 1e-10 * v_node.squaredNorm());
    }
  }
}

TEST(YumaAlmanac, ErrorsNameFileAndLine) {
  const std::string text = kAlmanac;
  // A malformed number on PRN 12's eccentricity line.
  {
    const std::string bad = replace_line(text, "Eccentricity:               0.1000000000E+000",
                                         "Eccentricity:               0.1000000000E+000x");
    const int line = line_of(bad, "0.1000000000E+000x");
    const std::string err = error_of([&] { parse(bad); });
    EXPECT_NE(err.find("almanac.alm:" + std::to_string(line) + ":"), std::string::npos) << err;
    EXPECT_NE(err.find("Eccentricity"), std::string::npos) << err;
  }
  // An unknown key.
  {
    const std::string bad = replace_line(text, "Af0(s):                     0.1000000000E-003", "Colour:    red");
    const std::string err = error_of([&] { parse(bad); });
    EXPECT_NE(err.find("almanac.alm:" + std::to_string(line_of(bad, "Colour")) + ":"), std::string::npos) << err;
  }
  // A missing line: the error names the block's header line (line 1).
  {
    const std::string bad = replace_line(text, "week:                        173\n\n******** Week 173 almanac for PRN-05",
                                         "\n******** Week 173 almanac for PRN-05");
    const std::string err = error_of([&] { parse(bad); });
    EXPECT_NE(err.find("almanac.alm:1:"), std::string::npos) << err;
    EXPECT_NE(err.find("week:"), std::string::npos) << err;
  }
  // Eccentricity out of range, a repeated key, text before the first block.
  {
    const std::string bad = replace_line(text, "Eccentricity:               0.1000000000E+000",
                                         "Eccentricity:               1.5");
    const std::string err = error_of([&] { parse(bad); });
    EXPECT_NE(err.find("almanac.alm:" + std::to_string(line_of(bad, "1.5")) + ":"), std::string::npos) << err;
  }
  {
    const std::string bad = replace_line(text, "ID:                         12", "ID: 12\nID: 12");
    const std::string err = error_of([&] { parse(bad); });
    EXPECT_NE(err.find("almanac.alm:" + std::to_string(line_of(bad, "ID: 12") + 1) + ":"), std::string::npos) << err;
  }
  EXPECT_NE(error_of([&] { parse("hello\n" + text); }).find("almanac.alm:1:"), std::string::npos);
  // Duplicate healthy PRN and an almanac without healthy satellites.
  {
    const std::string bad = replace_line(text, "ID:                         12", "ID:                         01");
    EXPECT_NE(error_of([&] { parse(bad); }).find("twice"), std::string::npos);
  }
  {
    std::string bad = replace_line(text, "Health:                     000", "Health:                     001");
    bad = replace_line(bad, "Health:                     000", "Health:                     001");
    EXPECT_NE(error_of([&] { parse(bad); }).find("no healthy"), std::string::npos);
  }
}

// ================================================================ visibility

constexpr double kMask = 10.0 * kDeg;

TEST(Visibility, ElevationMask) {
  const VisibilitySpec spec;  // 10 deg mask, no canyon
  EXPECT_NEAR(spec.elevation_mask, kMask, 1e-15);
  EXPECT_FALSE(visible(spec, 9.9 * kDeg, 0.0, 0.0));
  EXPECT_TRUE(visible(spec, 10.0 * kDeg, 0.0, 0.0));
  EXPECT_TRUE(visible(spec, 10.1 * kDeg, 123 * kDeg, 0.0));
  EXPECT_FALSE(visible(spec, -5.0 * kDeg, 0.0, 0.0));
}

// Street 20 m wide, walls 20 m high: across the street the wall top is at
// atan(2 h / w) = atan(2) = 63.43 deg; at 30 deg off the street axis the wall
// is d = (w/2) / sin 30 = 20 m away, its top at atan(20 / 20) = 45 deg.
TEST(Visibility, UrbanCanyon) {
  VisibilitySpec spec;
  spec.canyon = true;
  spec.street_width = 20.0;
  spec.building_height = 20.0;
  const double across = std::atan(2.0);
  for (const double heading : {0.0, 90 * kDeg, 217 * kDeg}) {
    // Along the street (either way): only the mask applies.
    EXPECT_TRUE(visible(spec, 11 * kDeg, heading, heading));
    EXPECT_TRUE(visible(spec, 11 * kDeg, heading + kPi, heading));
    EXPECT_FALSE(visible(spec, 9 * kDeg, heading, heading));
    // Across: blocked below atan(2 h / w), visible above.
    for (const double side : {90 * kDeg, -90 * kDeg}) {
      EXPECT_FALSE(visible(spec, across - 0.5 * kDeg, heading + side, heading));
      EXPECT_TRUE(visible(spec, across + 0.5 * kDeg, heading + side, heading));
    }
    EXPECT_FALSE(visible(spec, 44 * kDeg, heading + 30 * kDeg, heading));
    EXPECT_TRUE(visible(spec, 46 * kDeg, heading + 30 * kDeg, heading));
    EXPECT_FALSE(visible(spec, 44 * kDeg, heading + 150 * kDeg, heading));
    EXPECT_TRUE(visible(spec, 46 * kDeg, heading - 30 * kDeg, heading));
    EXPECT_TRUE(visible(spec, 90 * kDeg, heading + 90 * kDeg, heading));
  }
  // A satellite due north is along a north-south street but across an east-west one.
  EXPECT_TRUE(visible(spec, 30 * kDeg, 0.0, 0.0));
  EXPECT_FALSE(visible(spec, 30 * kDeg, 0.0, 90 * kDeg));
  // No buildings: the mask alone.
  spec.building_height = 0.0;
  EXPECT_TRUE(visible(spec, 11 * kDeg, 90 * kDeg, 0.0));
}

TEST(Visibility, SpecChecks) {
  VisibilitySpec spec;
  EXPECT_NO_THROW(check_visibility_spec(spec));
  spec.elevation_mask = 95 * kDeg;
  EXPECT_THROW(check_visibility_spec(spec), std::invalid_argument);
  spec = VisibilitySpec{};
  spec.canyon = true;
  spec.street_width = 0.0;
  EXPECT_THROW(check_visibility_spec(spec), std::invalid_argument);
  spec.street_width = 10.0;
  spec.building_height = -1.0;
  EXPECT_THROW(check_visibility_spec(spec), std::invalid_argument);
}

// At the equator / longitude 0 antenna the NED axes are N = +z, E = +y,
// D = -x: satellites are put at chosen elevations and azimuths by hand.
TEST(Visibility, VisibleSatellitesOfASet) {
  const Vector3d r_ea_e(nav::wgs84::R0, 0.0, 0.0);
  struct Sky {
    int id;
    double el, az;
  };
  const Sky sky[] = {{3, 5 * kDeg, 0.0}, {7, 30 * kDeg, 0.0}, {8, 60 * kDeg, 90 * kDeg}, {9, 80 * kDeg, 200 * kDeg},
                     {11, 40 * kDeg, 180 * kDeg}};
  nav::SatelliteSet all;
  for (const Sky& k : sky) {
    const Vector3d u_e(std::sin(k.el), std::cos(k.el) * std::sin(k.az), std::cos(k.el) * std::cos(k.az));
    nav::SatelliteState& s = all.sat[static_cast<std::size_t>(all.count++)];
    s.id = k.id;
    s.r_es_e = r_ea_e + 2.2e7 * u_e;
  }
  nav::SatelliteSet out;
  visible_satellites(VisibilitySpec{}, r_ea_e, 0.0, all, out);
  ASSERT_EQ(out.count, 4);  // PRN 3 below the mask
  EXPECT_EQ(out.sat[0].id, 7);
  EXPECT_EQ(out.sat[3].id, 11);
  EXPECT_EQ(out.sat[0].r_es_e, all.sat[1].r_es_e);

  VisibilitySpec canyon;
  canyon.canyon = true;  // north-south street, 20 m wide, 20 m walls
  canyon.street_width = 20.0;
  canyon.building_height = 20.0;
  visible_satellites(canyon, r_ea_e, 0.0, all, out);
  // 8 (60 deg, due east) is below atan(2) = 63.4 deg; 9 at 80 deg clears every wall.
  ASSERT_EQ(out.count, 3);
  EXPECT_EQ(out.sat[0].id, 7);
  EXPECT_EQ(out.sat[1].id, 9);
  EXPECT_EQ(out.sat[2].id, 11);
  // In place.
  nav::SatelliteSet same = all;
  visible_satellites(canyon, r_ea_e, 0.0, same, same);
  ASSERT_EQ(same.count, 3);
  EXPECT_EQ(same.sat[1].id, 9);
}

// Groves' 30-satellite constellation keeps 6..12 satellites above 10 deg at a
// mid-latitude all day, and a usable PDOP (a property of the design).
TEST(Visibility, NominalConstellationOverADay) {
  const Constellation c = nominal_constellation();
  const VisibilitySpec spec;
  for (const double lat : {45.0, 52.0}) {
    const Vector3d r_ea_e = nav::geodetic_to_ecef({lat * kDeg, -1.5 * kDeg, 100.0});
    nav::SatelliteSet all, vis;
    for (int k = 0; k <= 144; ++k) {  // every 10 minutes for 24 h
      const double t = 600.0 * k;
      satellites_at(c, t, all);
      visible_satellites(spec, r_ea_e, 0.0, all, vis);
      EXPECT_GE(vis.count, 6) << "lat " << lat << " t " << t;
      EXPECT_LE(vis.count, 12) << "lat " << lat << " t " << t;
      EXPECT_LT(nav::dop(r_ea_e, vis).pdop, 6.0) << "lat " << lat << " t " << t;
    }
  }
}

// ================================================================ no heap allocation per epoch

TEST(GnssSky, NoHeapAllocationPerEpoch) {
#if !defined(NAVMC_COUNT_ALLOCATIONS)
  GTEST_SKIP() << "allocation counting needs glibc without AddressSanitizer";
#else
  const Constellation nominal = nominal_constellation();
  const Constellation almanac = parse(kAlmanac);
  VisibilitySpec canyon;
  canyon.canyon = true;
  const Vector3d r_ea_e = nav::geodetic_to_ecef({45 * kDeg, 7 * kDeg, 200.0});
  nav::SatelliteSet all, vis;
  double sink = 0.0;
  ASSERT_EQ(allocations_of_one_malloc(), 1);  // the counter counts

  g_allocations.store(0);
  g_counting.store(true);
  for (int k = 0; k < 50; ++k) {
    const double t = 60.0 * k;
    satellites_at(nominal, t, all);
    visible_satellites(VisibilitySpec{}, r_ea_e, 0.3, all, vis);
    sink += nav::dop(r_ea_e, vis).gdop;
    visible_satellites(canyon, r_ea_e, 0.3, all, vis);
    satellites_at(almanac, t, all);
    sink += all.sat[0].r_es_e.x();
  }
  g_counting.store(false);
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_TRUE(std::isfinite(sink));
#endif
}

}  // namespace
}  // namespace navmc::sim
