#include "sim/gnss/constellation.hpp"

#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <istream>
#include <numbers>
#include <stdexcept>
#include <string>
#include <string_view>

namespace navmc::sim {

namespace {
using Eigen::Vector3d;
using nav::wgs84::mu;
using nav::wgs84::omega_ie;
constexpr double kPi = std::numbers::pi;
constexpr double kKeplerTolerance = 1e-13;  // [rad]
constexpr int kKeplerMaxIterations = 50;

// Groves (8.19) and its derivative (8.26): orbital-plane position (x, y) and
// rate (x', y') to ECEF, node longitude Omega with rate Omega', inclination i.
nav::SatelliteState orbit_to_ecef(double x, double y, double x_dot, double y_dot, double Omega, double Omega_dot,
                                  double i) {
  const double cO = std::cos(Omega), sO = std::sin(Omega), ci = std::cos(i), si = std::sin(i);
  nav::SatelliteState s;
  s.r_es_e = Vector3d(x * cO - y * ci * sO, x * sO + y * ci * cO, y * si);
  s.v_es_e = Vector3d(x_dot * cO - y_dot * ci * sO - Omega_dot * s.r_es_e.y(),
                      x_dot * sO + y_dot * ci * cO + Omega_dot * s.r_es_e.x(), y_dot * si);
  return s;
}

// tk of record a at scenario time t (see the header comment).
double almanac_tk(const Constellation& c, const AlmanacRecord& a, double t) {
  const AlmanacRecord& epoch = c.almanac.front();
  int dweek = (epoch.week - a.week) % 1024;  // YUMA weeks are often modulo 1024
  if (dweek >= 512) dweek -= 1024;
  if (dweek < -512) dweek += 1024;
  return t + c.time_offset + (epoch.toa - a.toa) + kSecondsPerWeek * dweek;
}

// ---- YUMA parsing
// Concatenation for error messages (operator+ chains trip GCC 12's -Wrestrict).
std::string cat(std::initializer_list<std::string_view> parts) {
  std::string s;
  for (const std::string_view p : parts) s.append(p);
  return s;
}

[[noreturn]] void fail(const std::string& name, int line, const std::string& what) {
  throw std::invalid_argument(cat({name, ":", std::to_string(line), ": ", what}));
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

// Lower case, runs of blanks collapsed to one space.
std::string normalize_key(std::string_view key) {
  std::string k;
  bool blank = false;
  for (const char ch : trim(key)) {
    if (std::isspace(static_cast<unsigned char>(ch))) {
      blank = true;
      continue;
    }
    if (blank) k += ' ';
    blank = false;
    k += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  }
  return k;
}

enum Field : int {
  f_id, f_health, f_ecc, f_toa, f_incl, f_omegadot, f_sqrta, f_omega0, f_argp, f_m0, f_af0, f_af1, f_week, f_count
};
constexpr std::array<std::string_view, f_count> kKeys = {
    "id",          "health",          "eccentricity",    "time of applicability(s)", "orbital inclination(rad)",
    "rate of right ascen(r/s)",       "sqrt(a) (m 1/2)", "right ascen at week(rad)", "argument of perigee(rad)",
    "mean anom(rad)",                 "af0(s)",          "af1(s/s)",                 "week"};
constexpr std::array<std::string_view, f_count> kKeysAsWritten = {
    "ID:",       "Health:",   "Eccentricity:",         "Time of Applicability(s):", "Orbital Inclination(rad):",
    "Rate of Right Ascen(r/s):",                       "SQRT(A)  (m 1/2):",         "Right Ascen at Week(rad):",
    "Argument of Perigee(rad):",                       "Mean Anom(rad):",           "Af0(s):",
    "Af1(s/s):", "week:"};

double parse_double(std::string_view v, const std::string& name, int line, std::string_view key) {
  if (v.size() > 1 && v.front() == '+') v.remove_prefix(1);
  double x = 0.0;
  const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
  if (ec != std::errc() || end != v.data() + v.size() || !std::isfinite(x))
    fail(name, line, cat({"'", key, "' needs a number, got '", v, "'"}));
  return x;
}

int parse_int(std::string_view v, const std::string& name, int line, std::string_view key) {
  if (v.size() > 1 && v.front() == '+') v.remove_prefix(1);
  int x = 0;
  const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
  if (ec != std::errc() || end != v.data() + v.size())
    fail(name, line, cat({"'", key, "' needs an integer, got '", v, "'"}));
  return x;
}

void set_field(AlmanacRecord& a, int field, std::string_view v, const std::string& name, int line) {
  const std::string_view key = kKeysAsWritten[static_cast<std::size_t>(field)];
  auto number = [&] { return parse_double(v, name, line, key); };
  auto range = [&](bool ok, const char* what) {
    if (!ok) fail(name, line, cat({"'", key, "' ", what, ", got '", v, "'"}));
  };
  switch (field) {
    case f_id:
      a.prn = parse_int(v, name, line, key);
      range(a.prn >= 1, "must be >= 1");
      break;
    case f_health:
      a.health = parse_int(v, name, line, key);
      range(a.health >= 0, "must be >= 0");
      break;
    case f_ecc:
      a.eccentricity = number();
      range(a.eccentricity >= 0.0 && a.eccentricity < 1.0, "must be in [0, 1)");
      break;
    case f_toa:
      a.toa = number();
      range(a.toa >= 0.0 && a.toa < kSecondsPerWeek, "must be in [0, 604800) s");
      break;
    case f_incl: a.inclination = number(); break;
    case f_omegadot: a.right_ascension_rate = number(); break;
    case f_sqrta:
      a.sqrt_a = number();
      range(a.sqrt_a > 0.0, "must be > 0");
      break;
    case f_omega0: a.right_ascension = number(); break;
    case f_argp: a.argument_of_perigee = number(); break;
    case f_m0: a.mean_anomaly = number(); break;
    case f_af0: a.af0 = number(); break;
    case f_af1: a.af1 = number(); break;
    case f_week:
      a.week = parse_int(v, name, line, key);
      range(a.week >= 0, "must be >= 0");
      break;
    default: break;
  }
}

// One block in progress.
struct Block {
  bool open = false;
  int header_line = 0;
  std::array<bool, f_count> seen{};
  AlmanacRecord record;
};

void close_block(Block& b, const std::string& name, Constellation& c) {
  if (!b.open) return;
  for (int f = 0; f < f_count; ++f)
    if (!b.seen[static_cast<std::size_t>(f)])
      fail(name, b.header_line,
           cat({"almanac block lacks the line '", kKeysAsWritten[static_cast<std::size_t>(f)], "'"}));
  b.open = false;
  if (b.record.health != 0) return;  // unhealthy: skipped
  for (const AlmanacRecord& other : c.almanac)
    if (other.prn == b.record.prn)
      fail(name, b.header_line, "PRN " + std::to_string(b.record.prn) + " appears twice");
  if (static_cast<int>(c.almanac.size()) >= nav::kMaxSatellites)
    fail(name, b.header_line, "more than " + std::to_string(nav::kMaxSatellites) + " healthy satellites");
  c.almanac.push_back(b.record);
}
}  // namespace

// ---- nominal

nav::SatelliteState nominal_satellite(int j, double t_c, double longitude_offset) {
  if (j < 1 || j > nominal_orbit::count)
    throw std::invalid_argument("nominal_satellite: satellite " + std::to_string(j) + " outside 1..30");
  const double r = nominal_orbit::radius;
  const double w_is = std::sqrt(mu / (r * r * r));                                        // Groves (8.8)
  const double u = 2.0 * kPi * (j - 1) / nominal_orbit::count + w_is * t_c;             // argument of latitude
  const double Omega = kPi * (j % nominal_orbit::planes) / 3.0 + longitude_offset - omega_ie * t_c;  // (8.16)
  const double cu = std::cos(u), su = std::sin(u);
  // Groves (8.14) position, (8.25) velocity in the orbital plane; (8.19), (8.26) to ECEF.
  nav::SatelliteState s =
      orbit_to_ecef(r * cu, r * su, -r * w_is * su, r * w_is * cu, Omega, -omega_ie, nominal_orbit::inclination);
  s.id = j;
  return s;
}

Constellation nominal_constellation(double time_offset, double longitude_offset) {
  if (!std::isfinite(time_offset) || !std::isfinite(longitude_offset))
    throw std::invalid_argument("nominal_constellation: time and longitude offsets must be finite");
  Constellation c;
  c.kind = Constellation::Kind::nominal;
  c.time_offset = time_offset;
  c.longitude_offset = longitude_offset;
  return c;
}

// ---- almanac

double eccentric_anomaly(double M, double e) {
  if (!(e >= 0.0 && e < 1.0))
    throw std::invalid_argument("eccentric_anomaly: eccentricity " + std::to_string(e) + " outside [0, 1)");
  M = std::remainder(M, 2.0 * kPi);  // [-pi, pi]
  double E = e < 0.8 ? M : (M < 0.0 ? -kPi : kPi);
  for (int it = 0; it < kKeplerMaxIterations; ++it) {
    const double dE = (E - e * std::sin(E) - M) / (1.0 - e * std::cos(E));  // Newton on M = E - e sin E
    E -= dE;
    if (std::abs(dE) < kKeplerTolerance) break;
  }
  return E;
}

nav::SatelliteState almanac_satellite(const AlmanacRecord& a, double tk) {
  const double e = a.eccentricity;
  const double A = a.sqrt_a * a.sqrt_a;
  const double n = std::sqrt(mu / (A * A * A));  // mean motion
  const double E = eccentric_anomaly(a.mean_anomaly + n * tk, e);
  const double sE = std::sin(E), cE = std::cos(E);
  const double one_m_ecosE = 1.0 - e * cE;
  const double sqrt_1me2 = std::sqrt(1.0 - e * e);
  const double nu = std::atan2(sqrt_1me2 * sE, cE - e);  // true anomaly
  const double Phi = nu + a.argument_of_perigee;        // argument of latitude
  const double r = A * one_m_ecosE;
  const double Omega = a.right_ascension + (a.right_ascension_rate - omega_ie) * tk - omega_ie * a.toa;
  // Rates.
  const double E_dot = n / one_m_ecosE;
  const double Phi_dot = sqrt_1me2 * E_dot / one_m_ecosE;
  const double r_dot = A * e * sE * E_dot;
  const double cP = std::cos(Phi), sP = std::sin(Phi);
  nav::SatelliteState s = orbit_to_ecef(r * cP, r * sP, r_dot * cP - r * Phi_dot * sP, r_dot * sP + r * Phi_dot * cP,
                                        Omega, a.right_ascension_rate - omega_ie, a.inclination);
  s.id = a.prn;
  return s;
}

Constellation parse_yuma_almanac(std::istream& in, const std::string& name, double time_offset) {
  if (!std::isfinite(time_offset)) throw std::invalid_argument(name + ": time offset must be finite");
  Constellation c;
  c.kind = Constellation::Kind::almanac;
  c.time_offset = time_offset;
  Block b;
  std::string text;
  int line = 0;
  while (std::getline(in, text)) {
    ++line;
    const std::string_view s = trim(text);
    if (s.empty()) continue;
    if (s.front() == '*') {  // "******** Week NNN almanac for PRN-XX ********"
      close_block(b, name, c);
      b = Block{};
      b.open = true;
      b.header_line = line;
      continue;
    }
    if (!b.open) fail(name, line, "text before the first '******** Week ... almanac for PRN-..' line");
    const std::size_t colon = s.find(':');
    if (colon == std::string_view::npos) fail(name, line, cat({"expected 'key: value', got '", s, "'"}));
    const std::string key = normalize_key(s.substr(0, colon));
    const std::string_view value = trim(s.substr(colon + 1));
    int field = -1;
    for (int f = 0; f < f_count; ++f)
      if (kKeys[static_cast<std::size_t>(f)] == key) field = f;
    if (field < 0) fail(name, line, cat({"unknown almanac field '", trim(s.substr(0, colon)), "'"}));
    if (b.seen[static_cast<std::size_t>(field)])
      fail(name, line, cat({"repeated field '", kKeysAsWritten[static_cast<std::size_t>(field)], "'"}));
    if (value.empty()) fail(name, line, cat({"'", kKeysAsWritten[static_cast<std::size_t>(field)], "' has no value"}));
    set_field(b.record, field, value, name, line);
    b.seen[static_cast<std::size_t>(field)] = true;
  }
  if (in.bad()) throw std::invalid_argument(name + ": read error");
  close_block(b, name, c);
  if (c.almanac.empty()) fail(name, line, "no healthy satellite in the almanac");
  return c;
}

Constellation read_yuma_almanac(const std::string& path, double time_offset) {
  // A regular file of at most 1 MB (a 32-satellite YUMA almanac is ~15 kB):
  // never a device or a pipe that would block or stream without end.
  constexpr std::uintmax_t kMaxAlmanacBytes = 1u << 20;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw std::invalid_argument(path + ": cannot open the almanac file (not a regular file)");
  if (std::filesystem::file_size(path, ec) > kMaxAlmanacBytes)
    throw std::invalid_argument(path + ": the almanac file is larger than 1 MB");
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot open the almanac file");
  return parse_yuma_almanac(in, path, time_offset);
}

// ---- per epoch

void satellites_at(const Constellation& c, double t, nav::SatelliteSet& out) {
  out.count = 0;
  if (c.kind == Constellation::Kind::nominal) {
    const double t_c = t + c.time_offset;
    for (int j = 1; j <= nominal_orbit::count; ++j) out.sat[static_cast<std::size_t>(j - 1)] = nominal_satellite(j, t_c, c.longitude_offset);
    out.count = nominal_orbit::count;
    return;
  }
  const int n = static_cast<int>(c.almanac.size());
  if (n == 0 || n > nav::kMaxSatellites)
    throw std::invalid_argument("satellites_at: an almanac constellation needs 1.." +
                                std::to_string(nav::kMaxSatellites) + " satellites, has " + std::to_string(n));
  for (int k = 0; k < n; ++k) {
    const AlmanacRecord& a = c.almanac[static_cast<std::size_t>(k)];
    out.sat[static_cast<std::size_t>(k)] = almanac_satellite(a, almanac_tk(c, a, t));
  }
  out.count = n;
}

}  // namespace navmc::sim
