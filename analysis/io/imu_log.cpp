// Reading a static IMU log; see imu_log.hpp for the format.
#include "analysis/io/imu_log.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string_view>
#include <system_error>
#include <vector>

#include "analysis/strings.hpp"

namespace navmc::analysis::io {

namespace {

constexpr double kMaxRateHz = 2000.0;  // navmc's IMU rate limit (config/sensors_config.cpp)
constexpr int kRoles = 7;
constexpr const char* kRoleNames[kRoles] = {"time", "gyro x", "gyro y", "gyro z", "accel x", "accel y", "accel z"};
using Columns = std::array<std::size_t, kRoles>;

[[noreturn]] void fail_at(const std::string& path, int line, const std::string& msg) {
  throw FormatError(path + ":" + std::to_string(line) + ": " + msg);
}

// Fields of a line: comma-separated when it has a comma, else whitespace-separated.
std::vector<std::string> split_fields(std::string_view line) {
  std::vector<std::string> f;
  if (line.find(',') != std::string_view::npos) {
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = line.find(',', start);
      f.emplace_back(trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    return f;
  }
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t j = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > j) f.emplace_back(line.substr(j, i - j));
  }
  return f;
}

bool parse_number(std::string_view s, double& v) {
  if (s.size() > 1 && s[0] == '+' && s[1] != '-') s.remove_prefix(1);
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && p == s.data() + s.size() && std::isfinite(v);
}

// Header name -> comparable form: a trailing "(unit)" / "[unit]" dropped,
// lower case, without ' ', '_', '-', '.'.
std::string normalize(std::string_view s) {
  s = trim(s);
  if (!s.empty() && (s.back() == ')' || s.back() == ']')) {
    const std::size_t open = s.find_last_of(s.back() == ')' ? '(' : '[');
    if (open != std::string_view::npos && open > 0) s = trim(s.substr(0, open));
  }
  std::string out;
  for (const char ch : s)
    if (ch != ' ' && ch != '_' && ch != '-' && ch != '.') out += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return out;
}

// The role names a header is searched for (imu_log.hpp).
std::vector<std::string> aliases(int role) {
  if (role == 0) return {"t", "time", "timestamp", "sec", "seconds"};
  const char axis = "xyz"[(role - 1) % 3];
  static const char* const gyro[] = {"g", "gyro", "gyr", "gyroscope", "w", "omega", "wib", "angvel", "dtheta", "dang"};
  static const char* const accel[] = {"a", "acc", "accel", "accelerometer", "f", "fib", "dv", "dvel"};
  std::vector<std::string> out;
  if (role <= 3) {
    for (const char* p : gyro) out.push_back(std::string(p) + axis);
  } else {
    for (const char* p : accel) out.push_back(std::string(p) + axis);
  }
  return out;
}

// Without --columns: fields 1..7 of a file without header, else the header's role names.
Columns default_columns(const std::vector<std::string>* header, std::size_t nfields, const std::string& path, int line) {
  Columns col{};
  if (!header) {
    if (nfields < kRoles)
      fail_at(path, line, "expected at least 7 fields (time, gyro x, y, z, accel x, y, z), found " + std::to_string(nfields));
    for (int r = 0; r < kRoles; ++r) col[static_cast<std::size_t>(r)] = static_cast<std::size_t>(r);
    return col;
  }
  for (int r = 0; r < kRoles; ++r) {
    const std::vector<std::string> names = aliases(r);
    bool found = false;
    for (std::size_t k = 0; k < header->size() && !found; ++k) {
      if (std::find(names.begin(), names.end(), normalize((*header)[k])) != names.end()) {
        col[static_cast<std::size_t>(r)] = k;
        found = true;
      }
    }
    if (!found)
      fail_at(path, line,
              std::string("the header has no ") + kRoleNames[r] + " column (names tried: " + join(names, ", ") +
                  "); name the columns with --columns, e.g. --columns t,gx,gy,gz,ax,ay,az");
  }
  return col;
}

// --columns: seven field numbers (1 = first) or header names.
Columns named_columns(const std::string& spec, const std::vector<std::string>* header, std::size_t nfields,
                      const std::string& path) {
  Columns col{};
  std::vector<std::string> items;
  for (const std::string& s : split_fields(spec))
    if (!s.empty()) items.push_back(s);
  if (items.size() != static_cast<std::size_t>(kRoles))
    throw FormatError("--columns: expected 7 entries (time, gyro x, y, z, accel x, y, z), got " +
                      std::to_string(items.size()));
  for (int r = 0; r < kRoles; ++r) {
    const std::string& it = items[static_cast<std::size_t>(r)];
    std::size_t& c = col[static_cast<std::size_t>(r)];
    if (std::all_of(it.begin(), it.end(), [](char ch) { return std::isdigit(static_cast<unsigned char>(ch)) != 0; })) {
      const long k = std::strtol(it.c_str(), nullptr, 10);
      if (k < 1 || static_cast<std::size_t>(k) > nfields)
        throw FormatError("--columns: field " + it + " of " + kRoleNames[r] + ", but " + path + " has " +
                          std::to_string(nfields) + " fields per line (1 = first)");
      c = static_cast<std::size_t>(k - 1);
      continue;
    }
    if (!header)
      throw FormatError("--columns: '" + it + "' is a name, but " + path +
                        " has no header line; give field numbers (1 = first)");
    // an exact name first, then the normalized form
    auto exact = std::find(header->begin(), header->end(), it);
    if (exact == header->end())
      exact = std::find_if(header->begin(), header->end(), [&](const std::string& h) { return normalize(h) == normalize(it); });
    if (exact == header->end())
      throw FormatError("--columns: no column '" + it + "' in the header of " + path + " (" + join(*header, ", ") + ")");
    c = static_cast<std::size_t>(exact - header->begin());
  }
  return col;
}

// Field index (0-based) of each role; no field twice.
Columns resolve_columns(const std::string& spec, const std::vector<std::string>* header, std::size_t nfields,
                        const std::string& path, int line) {
  const Columns col = spec.empty() ? default_columns(header, nfields, path, line) : named_columns(spec, header, nfields, path);
  for (int a = 0; a < kRoles; ++a)
    for (int b = 0; b < a; ++b)
      if (col[static_cast<std::size_t>(a)] == col[static_cast<std::size_t>(b)])
        throw FormatError(std::string("--columns: ") + kRoleNames[b] + " and " + kRoleNames[a] + " are the same field (" +
                          std::to_string(col[static_cast<std::size_t>(a)] + 1) + ")");
  return col;
}

// The median time step, its rate check and the steps outside [0.5, 1.5] of it;
// rates become increments over the median step.
void finish_log(ImuLog& log, const std::vector<int>& line_of, const std::string& path, bool increments) {
  std::vector<double> steps(log.time.size() - 1);
  for (std::size_t k = 0; k + 1 < log.time.size(); ++k) steps[k] = log.time[k + 1] - log.time[k];
  std::vector<double> sorted = steps;
  const auto mid = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
  std::nth_element(sorted.begin(), mid, sorted.end());
  log.dt = *mid;
  if (1.0 / log.dt > kMaxRateHz)
    throw FormatError(path + ": the median time step " + fmt("%.6g", log.dt) + " s gives " + fmt("%.6g", 1.0 / log.dt) +
                      " Hz, above navmc's IMU limit of 2 kHz (is the time column in seconds?)");
  for (std::size_t k = 0; k < steps.size(); ++k) {
    if (steps[k] < 0.5 * log.dt || steps[k] > 1.5 * log.dt) {
      if (log.irregular_steps == 0) log.first_irregular_line = line_of[k + 1];
      ++log.irregular_steps;
    }
  }
  if (!increments)
    for (double& x : log.increments) x *= log.dt;  // rate -> increment over the median step
}

}  // namespace

ImuLog read_imu_log(const std::string& path, const ImuLogLayout& f) {
  std::ifstream in(path);
  if (!in) throw FormatError(path + ": cannot open the log file");

  ImuLog log;
  std::vector<int> line_of;  // line number of each sample (for the irregular-step report)
  std::vector<std::string> header;
  bool have_layout = false;
  std::size_t nfields = 0;
  int layout_line = 0;
  Columns col{};
  std::string raw;
  int lineno = 0;
  while (std::getline(in, raw)) {
    ++lineno;
    std::string_view line = raw;
    if (const std::size_t hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    line = trim(line);
    if (line.empty()) continue;
    const std::vector<std::string> fields = split_fields(line);
    if (!have_layout) {
      have_layout = true;
      nfields = fields.size();
      layout_line = lineno;
      double v = 0.0;
      const bool numeric = std::all_of(fields.begin(), fields.end(), [&](const std::string& s) { return parse_number(s, v); });
      if (!numeric) {
        header = fields;
        col = resolve_columns(f.columns, &header, nfields, path, lineno);
        for (std::size_t c : col) log.columns.push_back(header[c]);
        continue;
      }
      col = resolve_columns(f.columns, nullptr, nfields, path, lineno);
      for (std::size_t c : col) log.columns.push_back(std::string("#") += std::to_string(c + 1));
    }
    if (fields.size() != nfields)
      fail_at(path, lineno,
              "expected " + std::to_string(nfields) + " fields (as on line " + std::to_string(layout_line) + "), found " +
                  std::to_string(fields.size()));
    double v[kRoles];
    for (int r = 0; r < kRoles; ++r) {
      const std::string& s = fields[col[static_cast<std::size_t>(r)]];
      if (!parse_number(s, v[r]))
        fail_at(path, lineno,
                std::string(kRoleNames[r]) + " (field " + std::to_string(col[static_cast<std::size_t>(r)] + 1) + ") '" + s +
                    "' is not a finite number");
    }
    if (!log.time.empty() && !(v[0] > log.time.back()))
      fail_at(path, lineno, std::string("time ") + fmt("%.17g", v[0]) + " s is not after the previous " + fmt("%.17g", log.time.back()) + " s");
    log.time.push_back(v[0]);
    line_of.push_back(lineno);
    for (int i = 0; i < 3; ++i) log.increments.push_back(v[1 + i] * f.gyro_si);
    for (int i = 0; i < 3; ++i) log.increments.push_back(v[4 + i] * f.accel_si);
  }
  if (in.bad()) throw FormatError(path + ": read error");
  log.samples = static_cast<std::int64_t>(log.time.size());
  if (log.samples < kImuFitMinSamples)
    throw FormatError(path + ": " + std::to_string(log.samples) + " data lines; the fit needs at least " +
                      std::to_string(kImuFitMinSamples));
  finish_log(log, line_of, path, f.increments);
  return log;
}

}  // namespace navmc::analysis::io
