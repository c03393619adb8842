#include "study/sweep_table.hpp"

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <sstream>

#include "analysis/strings.hpp"

namespace navmc::app {
namespace h5 = analysis::h5;
using analysis::fmt;
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double attr_or_nan(const h5::Group& g, const std::string& key) {
  return g.has_attr(key) ? g.attr_double(key) : kNaN;
}

// The values of a varied key as SI numbers, if every label is a quantity of one dimension.
struct NumericKey {
  bool numeric = false;
  std::vector<double> si;
  std::string units;
  std::string display_unit;  // the unit every label is written in ("" if they differ or have none)
  double display_scale = 1.0;
};

NumericKey numeric_key(const std::vector<std::string>& labels) {
  NumericKey k;
  std::optional<Dim> dim;
  std::optional<std::string> unit;
  bool same_unit = true;
  for (const std::string& l : labels) {
    Quantity q;
    try {
      q = parse_quantity(l);
    } catch (const UnitError&) {
      return NumericKey{};
    }
    if (q.had_unit) {
      if (dim && !(*dim == q.dim)) return NumericKey{};
      dim = q.dim;
    }
    const auto nu = split_number_unit(l);
    const std::string u = nu ? nu->second : "";
    if (!unit) unit = u;
    if (*unit != u) same_unit = false;
    k.si.push_back(q.value);
  }
  k.numeric = true;
  k.units = dim ? si_unit(*dim) : "";
  if (same_unit && unit && !unit->empty()) {
    k.display_unit = *unit;
    k.display_scale = parse_quantity("1 " + *unit).value;
  }
  return k;
}

std::string display_value(const NumericKey& k, double si) {
  if (std::isnan(si)) return "-";
  if (!k.display_unit.empty()) {
    std::string s = fmt("%.4g", si / k.display_scale) + " " + k.display_unit;
    if (!k.units.empty() && k.display_unit != k.units) s += " = " + fmt("%.4g", si) + " " + k.units;
    return s;
  }
  return fmt("%.4g", si) + (k.units.empty() ? "" : " " + k.units);
}

SweepColumn real_column(const std::string& name, const std::string& units, std::vector<double> v) {
  SweepColumn c;
  c.name = name;
  c.units = units;
  c.type = SweepColumn::Type::real;
  c.real = std::move(v);
  return c;
}

// Header pieces: split after '_' and '.', packed greedily into lines of at most `width`.
std::vector<std::string> wrap_name(const std::string& name, std::size_t width) {
  std::vector<std::string> pieces;
  std::string cur;
  for (char ch : name) {
    cur += ch;
    if (ch == '_' || ch == '.') {
      pieces.push_back(cur);
      cur.clear();
    }
  }
  if (!cur.empty()) pieces.push_back(cur);
  std::vector<std::string> lines;
  std::string line;
  for (const auto& p : pieces) {
    if (!line.empty() && line.size() + p.size() > width) {
      lines.push_back(line);
      line.clear();
    }
    line += p;
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

std::string point_label(const SweepTable& t, std::int64_t p) {
  std::string s;
  for (const auto& c : t.columns) {
    if (!c.varied) continue;
    s += (s.empty() ? "" : ", ") + c.name + "=" + c.text[static_cast<std::size_t>(p)];
  }
  return s;
}

}  // namespace

namespace {

// The metrics of a covariance point (the budget layout): the ensemble RMS a
// Monte-Carlo run would estimate, sqrt(sigma^2 + mean^2) per component.
PointMetrics read_budget_metrics(const h5::Group& point) {
  PointMetrics m;
  m.diverged_trials = 0;
  const h5::Array time = point.read("time");
  const h5::Array sd = point.read("covariance/position_ned/true");
  const h5::Array mu = point.read("covariance/position_ned/mean");
  const std::size_t K = time.size();
  auto ms = [&](std::size_t k, std::size_t c) { return sd(k, c) * sd(k, c) + mu(k, c) * mu(k, c); };
  auto horizontal = [&](std::size_t k) { return std::sqrt(ms(k, 0) + ms(k, 1)); };
  m.final_horizontal_error = horizontal(K - 1);
  m.final_vertical_error = std::sqrt(ms(K - 1, 2));
  double h = 0.0, v = 0.0;
  for (std::size_t k = 0; k < K; ++k) {
    h += ms(k, 0) + ms(k, 1);
    v += ms(k, 2);
  }
  m.rms_horizontal_error = std::sqrt(h / static_cast<double>(K));
  m.rms_vertical_error = std::sqrt(v / static_cast<double>(K));
  const h5::Array outages = point.read("outages");
  const std::size_t n_out = outages.shape.empty() ? 0 : outages.shape[0];
  for (std::size_t i = 0; i < n_out; ++i) {
    double e = kNaN;
    for (std::size_t k = K; k-- > 0;)
      if (time(k) < outages(i, 1)) {
        if (time(k) >= outages(i, 0)) e = horizontal(k);
        break;
      }
    m.outage_horizontal_error.push_back(e);
    if (!std::isnan(e) && !(e <= m.max_outage_horizontal_error)) m.max_outage_horizontal_error = e;
  }
  // The dominant source: at the epoch of max_outage_horizontal_error (the
  // final epoch without an outage), the largest share of the true horizontal variance.
  std::size_t at = K - 1;
  for (std::size_t k = 0; k < K && !std::isnan(m.max_outage_horizontal_error); ++k)
    if (horizontal(k) == m.max_outage_horizontal_error) at = k;
  if (point.exists("budget/position_ned")) {
    const h5::Group b = point.open_group("budget/position_ned");
    double best = -1.0, total = sd(at, 0) * sd(at, 0) + sd(at, 1) * sd(at, 1);
    for (const std::string& src : b.attr_strings("sources")) {
      const h5::Array a = b.read(src);
      const double v = a(at, 0) + a(at, 1);
      if (v > best) {
        best = v;
        m.dominant_source = src;
        m.dominant_source_share = total > 0.0 ? v / total : kNaN;
      }
    }
  }
  return m;
}

}  // namespace

PointMetrics read_point_metrics(const h5::Group& point) {
  if (point.exists("covariance")) return read_budget_metrics(point);
  PointMetrics m;
  const h5::Group s = point.open_group("summary");
  m.final_horizontal_error = s.attr_double("final_horizontal_rms");
  m.final_vertical_error = s.attr_double("final_vertical_rms");
  m.rms_horizontal_error = s.attr_double("time_rms_horizontal");
  m.rms_vertical_error = s.attr_double("time_rms_vertical");
  m.cep95 = s.attr_double("cep95");
  m.nees_position_share = attr_or_nan(s, "nees_position_inside_share");
  m.nees_velocity_share = attr_or_nan(s, "nees_velocity_inside_share");
  m.nees_attitude_share = attr_or_nan(s, "nees_attitude_inside_share");
  m.nees_share = attr_or_nan(s, "nees_inside_share");
  m.nis_share = attr_or_nan(s, "nis_inside_share");
  m.mean_nis = attr_or_nan(s, "mean_nis");
  m.diverged_trials = s.attr_int64("diverged_trials");

  // Outage ends: the ensemble-RMS horizontal error at the last statistics epoch before
  // GNSS returns (windows are half-open [start, end): the fix at `end` is used).
  const h5::Array time = point.read("time");
  const h5::Array rms = point.read("errors/position_ned/rms");
  const h5::Array outages = point.read("outages");
  const std::size_t n_out = outages.shape.empty() ? 0 : outages.shape[0];
  for (std::size_t i = 0; i < n_out; ++i) {
    const double start = outages(i, 0), end = outages(i, 1);
    double e = kNaN;
    for (std::size_t k = time.size(); k-- > 0;) {
      if (time(k) < end) {
        if (time(k) >= start) e = std::hypot(rms(k, 0), rms(k, 1));
        break;
      }
    }
    m.outage_horizontal_error.push_back(e);
    if (!std::isnan(e) && !(e <= m.max_outage_horizontal_error)) m.max_outage_horizontal_error = e;
  }
  return m;
}

const SweepColumn* SweepTable::column(const std::string& name) const {
  for (const auto& c : columns)
    if (c.name == name) return &c;
  return nullptr;
}

double interpolate_crossing(double x0, double y0, double x1, double y1, double yt, bool log_x) {
  const bool log_y = log_x && y0 > 0.0 && y1 > 0.0 && yt > 0.0;
  const double u0 = log_x ? std::log(x0) : x0, u1 = log_x ? std::log(x1) : x1;
  const double v0 = log_y ? std::log(y0) : y0, v1 = log_y ? std::log(y1) : y1, vt = log_y ? std::log(yt) : yt;
  if (!(v1 != v0)) return kNaN;
  const double u = u0 + (vt - v0) / (v1 - v0) * (u1 - u0);
  return log_x ? std::exp(u) : u;
}

namespace {

// The point column and one column per varied key (numeric when every label is a quantity).
void varied_columns(const SweepDefinition& def, std::size_t n, SweepTable& t, std::vector<NumericKey>& numeric) {
  SweepColumn point;
  point.name = "point";
  point.type = SweepColumn::Type::integer;
  for (std::size_t p = 0; p < n; ++p) point.integer.push_back(static_cast<std::int64_t>(p));
  t.columns.push_back(point);
  for (const std::string& key : t.varied) {
    std::vector<std::string> labels;
    for (std::size_t p = 0; p < n; ++p)
      for (const auto& a : def.assignment(p))
        if (a.path == key) labels.push_back(a.label);
    NumericKey nk = numeric_key(labels);
    SweepColumn c;
    c.name = key;
    c.varied = true;
    c.text = labels;
    if (nk.numeric) {
      c.type = SweepColumn::Type::real;
      c.real = nk.si;
      c.units = nk.units;
    } else {
      c.type = SweepColumn::Type::text;
    }
    numeric.push_back(nk);
    t.columns.push_back(c);
  }
}

// The metric columns (sweep_table.hpp); returns the most outages a point has.
std::size_t metric_columns(const std::vector<PointMetrics>& metrics, SweepTable& t) {
  auto col = [&](const char* name, const char* units, double PointMetrics::*field) {
    std::vector<double> v;
    for (const auto& m : metrics) v.push_back(m.*field);
    t.columns.push_back(real_column(name, units, std::move(v)));
  };
  col("final_horizontal_error", "m", &PointMetrics::final_horizontal_error);
  col("final_vertical_error", "m", &PointMetrics::final_vertical_error);
  col("rms_horizontal_error", "m", &PointMetrics::rms_horizontal_error);
  col("rms_vertical_error", "m", &PointMetrics::rms_vertical_error);
  col("cep95", "m", &PointMetrics::cep95);
  col("max_outage_horizontal_error", "m", &PointMetrics::max_outage_horizontal_error);
  std::size_t outages = 0;
  for (const auto& m : metrics) outages = std::max(outages, m.outage_horizontal_error.size());
  for (std::size_t i = 0; i < outages; ++i) {
    std::vector<double> v;
    for (const auto& m : metrics) v.push_back(i < m.outage_horizontal_error.size() ? m.outage_horizontal_error[i] : kNaN);
    t.columns.push_back(real_column("outage_" + std::to_string(i) + "_horizontal_error", "m", std::move(v)));
  }
  col("nees_position_share", "1", &PointMetrics::nees_position_share);
  col("nees_velocity_share", "1", &PointMetrics::nees_velocity_share);
  col("nees_attitude_share", "1", &PointMetrics::nees_attitude_share);
  col("nees_share", "1", &PointMetrics::nees_share);
  col("nis_share", "1", &PointMetrics::nis_share);
  col("mean_nis", "1", &PointMetrics::mean_nis);
  SweepColumn div;
  div.name = "diverged_trials";
  div.units = "1";
  div.type = SweepColumn::Type::integer;
  for (const auto& m : metrics) div.integer.push_back(m.diverged_trials);
  t.columns.push_back(div);
  if (std::any_of(metrics.begin(), metrics.end(), [](const PointMetrics& m) { return !m.dominant_source.empty(); })) {
    SweepColumn dom;
    dom.name = "dominant_source";
    dom.type = SweepColumn::Type::text;
    for (const auto& m : metrics) dom.text.push_back(m.dominant_source);
    t.columns.push_back(dom);
    col("dominant_source_share", "1", &PointMetrics::dominant_source_share);
  }
  return outages;
}

// The target's crossing along the single numeric varied key: interpolated between the
// cheapest meeting point and its worse neighbour (in the key's order) that misses.
void target_crossing(const SweepDefinition& def, const SweepTable& t, const std::vector<NumericKey>& numeric,
                     const SweepColumn& c, TargetResult& r) {
  const std::size_t n = c.real.size();
  const bool at_most = r.target.sense == TargetSense::at_most;
  auto worse = [&](double a, double b) { return at_most ? a > b : a < b; };
  std::size_t numeric_keys = 0, key_col = 0;
  for (std::size_t k = 0; k < t.varied.size(); ++k)
    if (numeric[k].numeric) {
      ++numeric_keys;
      key_col = k;
    }
  if (t.varied.size() != 1 || numeric_keys != 1) {
    r.crossing_text = "no interpolation: it needs exactly one varied key with numeric values";
    return;
  }
  r.crossing_key = t.varied[0];
  if (r.cheapest < 0) {
    r.crossing_text = "no point meets the target";
    return;
  }
  const NumericKey& nk = numeric[key_col];
  const SweepKey* key = def.key(t.varied[0]);
  const auto [xmin, xmax] = std::minmax_element(nk.si.begin(), nk.si.end());
  const bool log_x = key->spacing == SweepSpacing::log ||
                     (key->spacing == SweepSpacing::list && *xmin > 0.0 && *xmax / *xmin >= 100.0);
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return nk.si[a] < nk.si[b]; });
  const auto pos = static_cast<std::size_t>(
      std::find(order.begin(), order.end(), static_cast<std::size_t>(r.cheapest)) - order.begin());
  std::int64_t other = -1;
  for (const std::size_t q : {pos - 1, pos + 1}) {
    if (q >= n) continue;  // pos - 1 wraps for pos = 0
    const std::size_t pq = order[q];
    if (r.meets[pq] || std::isnan(c.real[pq])) continue;
    if (other < 0 || worse(c.real[pq], c.real[static_cast<std::size_t>(other)])) other = static_cast<std::int64_t>(pq);
  }
  if (other < 0) {
    r.crossing_text = "every neighbour of the cheapest point meets the target: the crossing lies outside the swept range";
    return;
  }
  const auto ch = static_cast<std::size_t>(r.cheapest), ot = static_cast<std::size_t>(other);
  r.crossing = interpolate_crossing(nk.si[ch], c.real[ch], nk.si[ot], c.real[ot], r.target.value, log_x);
  r.crossing_text = std::isnan(r.crossing)
                        ? "the metric is flat between the bracketing points"
                        : display_value(nk, r.crossing) + ", " + (log_x ? "log-log" : "linear") +
                              " interpolation between points " + std::to_string(std::min(ch, ot)) + " and " +
                              std::to_string(std::max(ch, ot));
}

// One target: which points meet it, its cheapest point (the meeting one with the worst metric), its crossing.
TargetResult evaluate_target(const SweepDefinition& def, const SweepTable& t, const std::vector<NumericKey>& numeric,
                             const SweepTarget& tg, std::size_t outages) {
  const SweepColumn* c = t.column(tg.metric);
  if (c == nullptr || c->type != SweepColumn::Type::real)
    throw ConfigError("target " + tg.describe() + ": the points have no column '" + tg.metric + "'" +
                      (tg.metric.rfind("outage_", 0) == 0 ? " (their scenario has " + std::to_string(outages) +
                                                                (outages == 1 ? " outage" : " outages") +
                                                                ", numbered from 0)"
                                                          : ""));
  TargetResult r;
  r.target = tg;
  const bool at_most = tg.sense == TargetSense::at_most;
  auto worse = [&](double a, double b) { return at_most ? a > b : a < b; };
  for (std::size_t p = 0; p < c->real.size(); ++p) {
    r.meets.push_back(tg.met_by(c->real[p]));
    if (r.meets.back() && (r.cheapest < 0 || worse(c->real[p], c->real[static_cast<std::size_t>(r.cheapest)])))
      r.cheapest = static_cast<std::int64_t>(p);
  }
  target_crossing(def, t, numeric, *c, r);
  return r;
}

// The point meeting every target with the worst value of the first target's metric, and the `target` column.
void mark_cheapest(const SweepDefinition& def, SweepTable& t) {
  const std::size_t n = t.rows();
  std::vector<bool> all(n, true);
  for (const TargetResult& r : t.targets)
    for (std::size_t p = 0; p < n; ++p)
      if (!r.meets[p]) all[p] = false;
  const SweepColumn* first = t.column(def.targets.front().metric);
  const bool at_most = def.targets.front().sense == TargetSense::at_most;
  for (std::size_t p = 0; p < n; ++p) {
    if (!all[p]) continue;
    const double v = first->real[p];
    if (t.cheapest < 0 || (at_most ? v > first->real[static_cast<std::size_t>(t.cheapest)]
                                   : v < first->real[static_cast<std::size_t>(t.cheapest)]))
      t.cheapest = static_cast<std::int64_t>(p);
  }
  SweepColumn mark;
  mark.name = "target";
  mark.type = SweepColumn::Type::text;
  for (std::size_t p = 0; p < n; ++p)
    mark.text.push_back(static_cast<std::int64_t>(p) == t.cheapest ? "cheapest" : (all[p] ? "meets" : ""));
  t.columns.push_back(mark);
}

}  // namespace

SweepTable build_table(const SweepDefinition& def, const std::vector<PointMetrics>& metrics) {
  SweepTable t;
  t.varied = def.varied_keys();
  std::vector<NumericKey> numeric;
  varied_columns(def, metrics.size(), t, numeric);
  const std::size_t outages = metric_columns(metrics, t);
  if (def.targets.empty()) return t;
  for (const SweepTarget& tg : def.targets) t.targets.push_back(evaluate_target(def, t, numeric, tg, outages));
  mark_cheapest(def, t);
  return t;
}

void write_table(h5::Group& sweep, const SweepTable& t) {
  h5::Group table = sweep.create_group("table");
  std::vector<std::string> names;
  for (const auto& c : t.columns) {
    names.push_back(c.name);
    switch (c.type) {
      case SweepColumn::Type::integer: {
        h5::Dataset d = table.write_int64(c.name, c.integer);
        if (!c.units.empty()) d.set_attr("units", c.units);
        break;
      }
      case SweepColumn::Type::real: {
        h5::Dataset d = table.write(c.name, c.real);
        if (!c.units.empty()) d.set_attr("units", c.units);
        if (c.varied) d.set_attr("labels", c.text);
        break;
      }
      case SweepColumn::Type::text:
        table.write_strings(c.name, c.text);
        break;
    }
  }
  table.set_attr("varied", t.varied);
  table.set_attr("columns", names);
  sweep.set_attr("varied", t.varied);
  if (t.targets.empty()) return;
  std::vector<std::string> described, metric, texts;
  std::vector<double> value, crossing, cheapest;
  for (const auto& r : t.targets) {
    described.push_back(r.target.describe());
    metric.push_back(r.target.metric);
    value.push_back(r.target.value);
    crossing.push_back(r.crossing);
    texts.push_back(r.crossing_text);
    cheapest.push_back(static_cast<double>(r.cheapest));
  }
  sweep.set_attr("targets", described);
  sweep.set_attr("target_metrics", metric);
  sweep.set_attr("target_values", value);
  sweep.set_attr("target_cheapest_points", cheapest);
  sweep.set_attr("cheapest_point", t.cheapest);
  sweep.set_attr("crossing_key", t.targets.front().crossing_key);
  sweep.set_attr("crossing_values", crossing);
  sweep.set_attr("crossing_texts", texts);
}

std::string format_table(const SweepTable& t) {
  const std::size_t n = t.rows();
  struct Cell {
    std::vector<std::string> head;
    std::string units;
    std::vector<std::string> rows;
    bool right = true;
    std::size_t width = 0;
  };
  std::vector<Cell> cells;
  for (const auto& c : t.columns) {
    Cell cell;
    cell.head = wrap_name(c.name, 12);
    cell.units = c.units.empty() ? "" : "[" + c.units + "]";
    for (std::size_t p = 0; p < n; ++p) {
      switch (c.type) {
        case SweepColumn::Type::integer:
          cell.rows.push_back(std::to_string(c.integer[p]));
          break;
        case SweepColumn::Type::real:
          cell.rows.push_back(c.varied ? c.text[p] : (std::isnan(c.real[p]) ? "-" : fmt("%.4g", c.real[p])));
          break;
        case SweepColumn::Type::text:
          cell.rows.push_back(c.text[p]);
          break;
      }
    }
    if (c.varied) cell.units.clear();  // the labels carry their own units
    cell.right = !(c.varied || c.type == SweepColumn::Type::text);
    cell.width = cell.units.size();
    for (const auto& h : cell.head) cell.width = std::max(cell.width, h.size());
    for (const auto& r : cell.rows) cell.width = std::max(cell.width, r.size());
    cells.push_back(std::move(cell));
  }
  std::size_t head_lines = 0;
  for (const auto& c : cells) head_lines = std::max(head_lines, c.head.size());
  std::ostringstream os;
  auto put = [&](const Cell& c, const std::string& s, bool right) {
    const std::string pad(c.width - std::min(c.width, s.size()), ' ');
    os << "  " << (right ? pad + s : s + pad);
  };
  for (std::size_t l = 0; l < head_lines; ++l) {
    for (const auto& c : cells) {
      const std::size_t skip = head_lines - c.head.size();  // bottom-aligned headers
      put(c, l >= skip ? c.head[l - skip] : "", c.right);
    }
    os << "\n";
  }
  for (const auto& c : cells) put(c, c.units, c.right);
  os << "\n";
  for (const auto& c : cells) put(c, std::string(c.width, '-'), c.right);
  os << "\n";
  for (std::size_t p = 0; p < n; ++p) {
    for (const auto& c : cells) put(c, c.rows[p], c.right);
    os << "\n";
  }
  return os.str();
}

std::string format_targets(const SweepTable& t) {
  std::ostringstream os;
  const std::size_t n = t.rows();
  for (const auto& r : t.targets) {
    const std::size_t met = static_cast<std::size_t>(std::count(r.meets.begin(), r.meets.end(), true));
    const SweepColumn* c = t.column(r.target.metric);
    os << "target " << r.target.describe() << ": met by " << met << " of " << n << " points";
    if (r.cheapest >= 0)
      os << "; cheapest: point " << r.cheapest << " (" << point_label(t, r.cheapest) << "), " << r.target.metric
         << " = " << fmt("%.4g", c->real[static_cast<std::size_t>(r.cheapest)]) << " " << c->units;
    os << "\n";
    if (!r.crossing_key.empty()) os << "  " << r.crossing_key << " at the target: " << r.crossing_text << "\n";
  }
  if (t.targets.size() > 1) {
    if (t.cheapest >= 0)
      os << "cheapest point meeting every target: point " << t.cheapest << " (" << point_label(t, t.cheapest) << ")\n";
    else
      os << "no point meets every target\n";
  }
  return os.str();
}

std::string table_csv(const SweepTable& t) {
  std::ostringstream os;
  for (std::size_t i = 0; i < t.columns.size(); ++i) os << (i ? "," : "") << csv_field(t.columns[i].name);
  os << "\n";
  for (std::size_t p = 0; p < t.rows(); ++p) {
    for (std::size_t i = 0; i < t.columns.size(); ++i) {
      const SweepColumn& c = t.columns[i];
      os << (i ? "," : "");
      switch (c.type) {
        case SweepColumn::Type::integer:
          os << c.integer[p];
          break;
        case SweepColumn::Type::real:
          os << (std::isnan(c.real[p]) ? std::string("nan") : fmt("%.17g", c.real[p]));
          break;
        case SweepColumn::Type::text:
          os << csv_field(c.text[p]);
          break;
      }
    }
    os << "\n";
  }
  return os.str();
}

}  // namespace navmc::app
