// The budget file and its CSV table; see budget_file.hpp.
#include "study/budget_file.hpp"

#include <cstdio>
#include <vector>

#include "analysis/io/run_file.hpp"
#include "navmc/version.hpp"

namespace navmc::app {
namespace {

using engine::CovarianceQuantity;
using engine::CovarianceResult;
using engine::ErrorGroup;

std::string labels_of(const engine::ErrorGroupInfo& g, int i) {
  return std::string(engine::axis_labels(g.axes)[static_cast<std::size_t>(i)]);
}

}  // namespace

void write_budget_file(analysis::h5::Group& root, const engine::Scenario& s, const CovarianceResult& r) {
  root.set_attr("navmc_version", std::string(navmc::version));
  root.set_attr("scenario", s.resolved_yaml);
  root.set_attr("name", s.name);
  root.set_attr("created", analysis::h5::iso8601_utc_now());
  root.set_attr("kind", "budget");
  root.set_attr("state_size", static_cast<std::int64_t>(r.state_size));
  root.set_attr("gnss_updates", static_cast<std::int64_t>(r.updates));
  root.write("time", r.time).set_attr("units", "s");
  auto cov = root.require_group("covariance");
  auto bud = root.require_group("budget");
  for (const CovarianceQuantity& q : r.quantities) {
    const engine::ErrorGroupInfo& g = engine::info(q.group);
    std::vector<std::string> axes;
    for (int i = 0; i < g.dim; ++i) axes.push_back(labels_of(g, i));
    auto qg = cov.require_group(std::string(g.name));
    qg.set_attr("units", std::string(g.unit));
    qg.set_attr("axes", axes);
    qg.write("true", analysis::RowMatrixXd(q.true_sigma)).set_attr("units", std::string(g.unit));
    qg.write("filter", analysis::RowMatrixXd(q.filter_sigma)).set_attr("units", std::string(g.unit));
    qg.write("mean", analysis::RowMatrixXd(q.mean)).set_attr("units", std::string(g.unit));
    if (r.sources.empty()) continue;
    auto bg = bud.require_group(std::string(g.name));
    bg.set_attr("units", std::string(g.unit) + "^2");
    bg.set_attr("axes", axes);
    bg.set_attr("sources", r.sources);
    for (std::size_t si = 0; si < r.sources.size(); ++si)
      bg.write(r.sources[si], analysis::RowMatrixXd(q.budget[si])).set_attr("units", std::string(g.unit) + "^2");
  }
  const char* nees[3] = {"expected_nees_position", "expected_nees_velocity", "expected_nees_attitude"};
  for (int b = 0; b < 3; ++b) {
    auto d = cov.write(nees[b], r.expected_nees[static_cast<std::size_t>(b)]);
    d.set_attr("dof", static_cast<std::int64_t>(3));
  }
  std::vector<double> outages;
  for (const auto& o : s.gnss.outages) {
    outages.push_back(o.start);
    outages.push_back(o.start + o.duration);
  }
  root.write("outages", outages.data(), {static_cast<std::uint64_t>(s.gnss.outages.size()), 2});
}

std::string budget_csv(const CovarianceResult& r) {
  std::string out = "quantity,component,unit,source,variance,share_percent\n";
  const int k = static_cast<int>(r.time.size()) - 1;
  char buf[96];
  auto rows = [&](const std::string& name, const std::string& comp, const std::string& unit, const CovarianceQuantity& q,
                  std::initializer_list<int> comps) {
    double total = 0.0;
    for (int c : comps) total += q.true_sigma(k, c) * q.true_sigma(k, c);
    for (std::size_t s = 0; s < r.sources.size(); ++s) {
      double v = 0.0;
      for (int c : comps) v += q.budget[s](k, c);
      std::snprintf(buf, sizeof buf, ",%.9g,%.4f\n", v, total > 0.0 ? 100.0 * v / total : 0.0);
      out += name + "," + comp + "," + unit + "^2," + r.sources[s] + buf;
    }
    std::snprintf(buf, sizeof buf, ",%.9g,%.4f\n", total, 100.0);
    out += name + "," + comp + "," + unit + "^2,total" + buf;
  };
  for (const CovarianceQuantity& q : r.quantities) {
    const engine::ErrorGroupInfo& g = engine::info(q.group);
    for (int i = 0; i < g.dim; ++i) rows(std::string(g.name), labels_of(g, i), std::string(g.unit), q, {i});
    if (q.group == ErrorGroup::position_ned) rows(std::string(g.name), "horizontal", std::string(g.unit), q, {0, 1});
  }
  return out;
}

}  // namespace navmc::app
