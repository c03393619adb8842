// A run's metadata; see run_metadata.hpp.
#include "study/run_metadata.hpp"

#include <algorithm>
#include <limits>

#include "engine/gnss_sky.hpp"
#include "navmc/version.hpp"

namespace navmc::app {
namespace {

// The run's sky as the result file stores it (/gnss).
analysis::h5::GnssSkyData gnss_sky_data(const engine::GnssSky& sky, const sim::GnssSpec& g) {
  analysis::h5::GnssSkyData d;
  const std::size_t M = static_cast<std::size_t>(sky.epochs()), S = sky.ids.size();
  d.time = sky.time;
  d.ids.assign(sky.ids.begin(), sky.ids.end());
  d.azimuth.assign(M * S, std::numeric_limits<double>::quiet_NaN());
  d.elevation.assign(M * S, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t j = 0; j < M; ++j) {
    d.satellites.push_back(sky.visible_count(static_cast<int>(j)));
    const nav::Dop& p = sky.dop[j];
    d.dop.insert(d.dop.end(), {p.gdop, p.pdop, p.hdop, p.vdop, p.tdop});
    for (int i = sky.first[j]; i < sky.first[j + 1]; ++i) {
      const auto col = static_cast<std::size_t>(
          std::lower_bound(sky.ids.begin(), sky.ids.end(), sky.satellite[static_cast<std::size_t>(i)].id) -
          sky.ids.begin());
      d.azimuth[j * S + col] = sky.azimuth[static_cast<std::size_t>(i)];
      d.elevation[j * S + col] = sky.elevation[static_cast<std::size_t>(i)];
    }
  }
  d.min_satellites = sky.min_satellites(g);
  d.max_pdop = sky.max_pdop(g);
  return d;
}

}  // namespace

analysis::h5::RunMetadata run_metadata(const engine::Scenario& s, const sim::Truth& truth, const engine::RunResult& r) {
  analysis::h5::RunMetadata meta;
  meta.version = navmc::version;
  meta.scenario_yaml = s.resolved_yaml;
  meta.attributes["name"] = s.name;
  meta.seed = s.seed;
  meta.created = analysis::h5::iso8601_utc_now();
  meta.trials_requested = r.trials_requested;
  meta.complete = r.complete;
  for (const auto& o : s.gnss.outages) meta.outages.push_back({o.start, o.start + o.duration});
  if (s.gnss.enabled && s.gnss.uses_satellites()) meta.gnss = gnss_sky_data(engine::make_gnss_sky(s, truth), s.gnss);
  return meta;
}

}  // namespace navmc::app
