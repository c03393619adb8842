// The KF-GINS and CSV text files; see nav_text.hpp.
#include "analysis/io/nav_text.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "analysis/io/temp_file.hpp"

namespace navmc::analysis::io {
namespace fs = std::filesystem;
using Eigen::Vector3d;

namespace {

// One text line of numbers, 17 significant digits, separated by sep.
class Line {
 public:
  explicit Line(char sep) : sep_(sep) {}
  Line& operator<<(double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    if (!s_.empty()) s_ += sep_;
    s_ += buf;
    return *this;
  }
  Line& put(const Vector3d& v) { return *this << v(0) << v(1) << v(2); }
  std::string str() const { return s_ + "\n"; }

 private:
  char sep_;
  std::string s_;
};

char separator(TextFormat f) { return f == TextFormat::csv ? ',' : ' '; }

// The numeric rows of a text file: '#' comments and blank lines skipped, a
// first line that is not numbers is the header (returned); separators are
// commas or whitespace. Every row must have one of `widths` fields.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::vector<int> line;  // line number of each row
};

// The numbers of one line, or nothing when a field is not a number.
std::optional<std::vector<double>> numbers(const std::vector<std::string>& fields) {
  std::vector<double> row;
  for (const std::string& f : fields) {
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(f.c_str(), &end);
    if (end == f.c_str() || *end != '\0' || errno == ERANGE) return std::nullopt;
    row.push_back(v);
  }
  return row;
}

Table read_table(const std::string& path, std::initializer_list<std::size_t> widths) {
  std::ifstream in(path);
  if (!in) throw FormatError(path + ": cannot read");
  Table t;
  std::string text;
  int n = 0;
  while (std::getline(in, text)) {
    ++n;
    if (const auto h = text.find('#'); h != std::string::npos) text.erase(h);
    for (char& ch : text)
      if (ch == ',' || ch == '\t' || ch == '\r') ch = ' ';
    std::istringstream ss(text);
    std::vector<std::string> fields;
    for (std::string f; ss >> f;) fields.push_back(f);
    if (fields.empty()) continue;
    std::optional<std::vector<double>> row = numbers(fields);
    if (!row) {
      if (t.rows.empty() && t.header.empty()) {
        t.header = fields;
        continue;
      }
      throw FormatError(path + ":" + std::to_string(n) + ": not a number in '" + text + "'");
    }
    if (std::find(widths.begin(), widths.end(), row->size()) == widths.end()) {
      std::string w;
      for (std::size_t x : widths) w += (w.empty() ? "" : " or ") + std::to_string(x);
      throw FormatError(path + ":" + std::to_string(n) + ": " + std::to_string(row->size()) + " columns, expected " + w);
    }
    if (!t.rows.empty() && row->size() != t.rows.front().size())
      throw FormatError(path + ":" + std::to_string(n) + ": " + std::to_string(row->size()) +
                        " columns, the rows above have " + std::to_string(t.rows.front().size()));
    t.rows.push_back(std::move(*row));
    t.line.push_back(n);
  }
  if (t.rows.empty()) throw FormatError(path + ": no data rows");
  return t;
}

Vector3d at(const std::vector<double>& r, std::size_t i) { return Vector3d(r[i], r[i + 1], r[i + 2]); }

}  // namespace

std::optional<TextFormat> text_format_from(const std::string& w) {
  if (w == "kf-gins") return TextFormat::kf_gins;
  if (w == "csv") return TextFormat::csv;
  return std::nullopt;
}

TextFiles text_files(const fs::path& dir, TextFormat f) {
  if (f == TextFormat::kf_gins) return {dir / "imu.txt", dir / "gnss.txt", dir / "truth.nav", dir / "kf-gins.yaml"};
  return {dir / "imu.csv", dir / "gnss.csv", dir / "truth.csv", dir / "initial.yaml"};
}

void write_imu_text(const fs::path& file, TextFormat f, const std::vector<ImuRow>& rows) {
  std::string imu = f == TextFormat::csv ? "time,dtheta_x,dtheta_y,dtheta_z,dv_x,dv_y,dv_z\n" : "";
  for (const ImuRow& r : rows) imu += (Line(separator(f)) << r.time).put(r.dtheta).put(r.dv).str();
  write_text_atomically(file, imu);
}

void write_gnss_text(const fs::path& file, TextFormat f, const std::vector<FixRow>& rows) {
  const bool vel = !rows.empty() && rows.front().has_velocity;
  std::string gnss =
      f == TextFormat::csv
          ? (vel ? "time,latitude,longitude,height,v_n,v_e,v_d,sigma_n,sigma_e,sigma_d,sigma_v_n,sigma_v_e,sigma_v_d\n"
                 : "time,latitude,longitude,height,sigma_n,sigma_e,sigma_d\n")
          : "";
  for (const FixRow& x : rows) {
    Line l(separator(f));
    l << x.time << x.llh(0) << x.llh(1) << x.llh(2);
    if (vel) l.put(x.v_ned);
    l.put(x.position_sigma);
    if (vel) l.put(x.velocity_sigma);
    gnss += l.str();
  }
  write_text_atomically(file, gnss);
}

void write_truth_text(const fs::path& file, TextFormat f, const std::vector<TruthRow>& rows) {
  const bool csv = f == TextFormat::csv;
  std::string truth = csv ? "time,latitude,longitude,height,v_n,v_e,v_d,roll,pitch,yaw\n" : "";
  for (const TruthRow& r : rows) {
    Line l(separator(f));
    if (!csv) l << 0.0;  // GNSS week
    l << r.time;
    truth += l.put(r.llh).put(r.v_ned).put(r.rpy).str();
  }
  write_text_atomically(file, truth);
}

ImuText read_imu_text(const std::string& imu) {
  ImuText d;
  // 7 columns (time at the end of each interval).
  const Table ti = read_table(imu, {7});
  if (ti.rows.size() < 2) throw FormatError(imu + ": at least two IMU rows are needed");
  std::vector<double> steps;
  for (std::size_t k = 1; k < ti.rows.size(); ++k) steps.push_back(ti.rows[k][0] - ti.rows[k - 1][0]);
  std::vector<double> sorted = steps;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
  d.dt = sorted[sorted.size() / 2];
  if (!(d.dt > 0.0)) throw FormatError(imu + ": the times do not increase");
  for (std::size_t k = 0; k < steps.size(); ++k)
    if (std::abs(steps[k] - d.dt) > 1e-6 * std::max(1.0, d.dt) + 1e-9)
      throw FormatError(imu + ":" + std::to_string(ti.line[k + 1]) + ": IMU interval " + std::to_string(steps[k]) +
                        " s differs from the others' " + std::to_string(d.dt) + " s (uniform rates only)");
  d.t0 = ti.rows.front()[0] - d.dt;
  for (const auto& r : ti.rows) d.rows.push_back({r[0], at(r, 1), at(r, 4)});
  return d;
}

std::vector<FixRow> read_gnss_text(const std::string& gnss) {
  // 7 or 13 columns.
  const Table tg = read_table(gnss, {7, 13});
  std::vector<FixRow> out;
  for (std::size_t k = 0; k < tg.rows.size(); ++k) {
    const auto& r = tg.rows[k];
    FixRow f;
    f.time = r[0];
    if (k > 0 && !(f.time > tg.rows[k - 1][0]))
      throw FormatError(gnss + ":" + std::to_string(tg.line[k]) + ": fix times must increase");
    f.llh = at(r, 1);
    f.has_velocity = r.size() == 13;
    const std::size_t s0 = f.has_velocity ? 7 : 4;
    if (f.has_velocity) f.v_ned = at(r, 4);
    f.position_sigma = at(r, s0);
    if (f.has_velocity) f.velocity_sigma = at(r, 10);
    if (!(f.position_sigma.minCoeff() > 0.0) || (f.has_velocity && !(f.velocity_sigma.minCoeff() > 0.0)))
      throw FormatError(gnss + ":" + std::to_string(tg.line[k]) + ": a fix's sigma must be positive");
    out.push_back(f);
  }
  return out;
}

std::vector<TruthRow> read_truth_text(const std::string& truth) {
  // 11 columns (KF-GINS, week first) or 10 (csv).
  const Table tt = read_table(truth, {10, 11});
  const std::size_t o = tt.rows.front().size() == 11 ? 1 : 0;
  std::vector<TruthRow> out;
  for (const auto& r : tt.rows) out.push_back({r[o], at(r, o + 1), at(r, o + 4), at(r, o + 7)});
  return out;
}

}  // namespace navmc::analysis::io
