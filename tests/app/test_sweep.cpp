// Parameter sweeps: the definition (products, zips, ranges, targets), the
// resumable sweep file, and the physics of the IMU-grade trade study.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <unistd.h>

#include "analysis/io/h5.hpp"
#include "app/commands.hpp"
#include "config/node.hpp"
#include "app/sweep.hpp"
#include "study/sweep_definition.hpp"
#include "study/sweep_table.hpp"
#include "app/run.hpp"
#include "engine/tasks.hpp"
#include "nav/core/constants.hpp"

namespace {

namespace fs = std::filesystem;
namespace h5 = navmc::analysis::h5;
using namespace navmc::app;

const std::string kSource = NAVMC_SOURCE_DIR;

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("navmc_test_sweep_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Removes a test's directory, and the per-process parent once it is empty.
void remove_scratch(const fs::path& dir) {
  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::remove(dir.parent_path(), ec);  // fails (harmlessly) while other tests' directories remain
}

double si(const std::string& text) { return parse_quantity(text).value; }

// ---------------------------------------------------------------- definition

TEST(SweepDefinition, LogRangeIsGeometricInTheUnitOfItsLowEnd) {
  const auto k = parse_range("0.01 deg/h .. 10 deg/h, 7 log points", "test");
  ASSERT_TRUE(k.has_value());
  ASSERT_EQ(k->values.size(), 7u);
  EXPECT_EQ(k->spacing, SweepSpacing::log);
  EXPECT_EQ(k->values.front(), "0.01 deg/h");
  EXPECT_EQ(k->values.back(), "10 deg/h");
  for (std::size_t i = 0; i < 7; ++i) {
    // 0.01 deg/h * 10^(i/2): three decades on seven points; texts carry 6 significant digits.
    const double expected = 0.01 * std::pow(10.0, 0.5 * static_cast<double>(i)) * navmc::nav::units::deg_per_hour;
    EXPECT_NEAR(si(k->values[i]), expected, 1e-6 * expected) << k->values[i];
  }
  // The high end in another unit is converted to the low end's.
  const auto m = parse_range("100 ug .. 1 mg, 2 log points", "test");
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->values.back(), "1000 ug");
}

TEST(SweepDefinition, LinearRange) {
  const auto k = parse_range("0 m .. 2 m, 5 linear points", "test");
  ASSERT_TRUE(k.has_value());
  EXPECT_EQ(k->spacing, SweepSpacing::linear);
  EXPECT_EQ(k->values, (std::vector<std::string>{"0 m", "0.5 m", "1 m", "1.5 m", "2 m"}));
  EXPECT_EQ(parse_range("1 .. 3, 3 points", "t")->values, (std::vector<std::string>{"1", "2", "3"}));
  EXPECT_FALSE(parse_range("consumer", "t").has_value());
}

TEST(SweepDefinition, MalformedRangesAreConfigErrors) {
  for (const char* bad : {"1 .. 2 deg/h, 3 points", "1 m .. 2 s, 3 points", "0 m .. 1 m, 3 log points",
                          "1 m .. 2 m, 1 points", "1 m .. 2 m", "1 m .. 1 m, 3 points", "a .. b, 3 points"}) {
    EXPECT_THROW((void)parse_range(bad, "t"), ConfigError) << bad;
  }
}

TEST(SweepDefinition, CommaListsSplitOnlyAtTopLevel) {
  EXPECT_EQ(split_top_level("a, [1 ug, 2 ug, 0], {b: c, d: e}, 'x,y'"),
            (std::vector<std::string>{"a", "[1 ug, 2 ug, 0]", "{b: c, d: e}", "'x,y'"}));
  const SweepKey k = parse_key_option("imu.accel.bias.value=[1 ug, 0, 0],[2 ug, 0, 0]", "--vary");
  EXPECT_EQ(k.path, "imu.accel.bias.value");
  EXPECT_EQ(k.values.size(), 2u);
  EXPECT_THROW((void)parse_key_option("imu.preset", "--vary"), ConfigError);
  EXPECT_THROW((void)parse_key_option("imu..preset=a", "--vary"), ConfigError);
  EXPECT_THROW((void)parse_key_option("sweep.vary=a", "--vary"), ConfigError);
  EXPECT_THROW((void)parse_key_option("imu.preset=a,,b", "--vary"), ConfigError);
}

TEST(SweepDefinition, CartesianProductLastAxisFastestAndZippedKeysTogether) {
  const SweepDefinition d =
      combine_sweep(std::nullopt, {"a.x=1,2", "b=p,q,r"}, {"c.u=10,20", "c.v=u1,u2"}, {});
  ASSERT_EQ(d.axes.size(), 3u);
  EXPECT_EQ(d.point_count(), 2u * 3u * 2u);
  EXPECT_EQ(d.varied_keys(), (std::vector<std::string>{"a.x", "b", "c.u", "c.v"}));
  const auto p7 = d.assignment(7);  // indices (1, 0, 1)
  ASSERT_EQ(p7.size(), 4u);
  EXPECT_EQ(p7[0].value, "2");
  EXPECT_EQ(p7[1].value, "p");
  EXPECT_EQ(p7[2].value, "20");
  EXPECT_EQ(p7[3].value, "u2");
  std::set<std::string> seen;
  for (std::size_t p = 0; p < d.point_count(); ++p) {
    std::string s;
    for (const auto& a : d.assignment(p)) s += a.value + "|";
    seen.insert(s);
  }
  EXPECT_EQ(seen.size(), d.point_count());  // every combination once
  EXPECT_THROW((void)combine_sweep(std::nullopt, {}, {"c.u=1,2", "c.v=1,2,3"}, {}), ConfigError);
  EXPECT_THROW((void)combine_sweep(std::nullopt, {"a=1", "a=2"}, {}, {}), ConfigError);
  EXPECT_THROW((void)combine_sweep(std::nullopt, {"imu=1", "imu.preset=a"}, {}, {}), ConfigError);
  EXPECT_THROW((void)combine_sweep(std::nullopt, {}, {}, {}), ConfigError);
}

TEST(SweepDefinition, BlockWithVaryZipTargetAndCommandLineReplacingIt) {
  const TreePtr t = parse_yaml_text(
      "sweep:\n"
      "  vary:\n"
      "    imu.preset: [consumer, tactical]\n"
      "    imu.gyro.bias_instability.sigma: 0.1 deg/h .. 10 deg/h, 3 log points\n"
      "  zip:\n"
      "    gnss.position_noise: [1 m, 3 m]\n"
      "    gnss.velocity_noise: [0.02 m/s, 0.1 m/s]\n"
      "  target: {max_outage_horizontal_error: 10 m, nees_share: 90 %}\n",
      "block.yaml");
  const SweepDefinition b = parse_sweep_block(Node(t->entries.front().second, "sweep"));
  EXPECT_EQ(b.point_count(), 2u * 3u * 2u);
  EXPECT_EQ(b.axes[1].keys[0].spacing, SweepSpacing::log);
  EXPECT_EQ(b.axes[2].keys.size(), 2u);
  ASSERT_EQ(b.targets.size(), 2u);
  EXPECT_EQ(b.targets[0].sense, TargetSense::at_most);
  EXPECT_DOUBLE_EQ(b.targets[0].value, 10.0);
  EXPECT_EQ(b.targets[1].sense, TargetSense::at_least);
  EXPECT_DOUBLE_EQ(b.targets[1].value, 0.9);
  EXPECT_EQ(b.axes[0].keys[0].origins[1].file, "block.yaml");
  EXPECT_EQ(b.axes[0].keys[0].origins[1].line, 3);

  const SweepDefinition c = combine_sweep(b, {"imu.preset=navigation"}, {}, {});
  EXPECT_EQ(c.point_count(), 1u);
  EXPECT_EQ(c.targets.size(), 2u);  // targets kept from the block
  const SweepDefinition d = combine_sweep(b, {}, {}, {"cep95=2 m"});
  EXPECT_EQ(d.point_count(), b.point_count());
  ASSERT_EQ(d.targets.size(), 1u);
  EXPECT_EQ(d.targets[0].metric, "cep95");

  const TreePtr bad = parse_yaml_text("sweep: {vary: {a: [1]}, target: {max_outage_horizontal_eror: 1 m}}\n", "b.yaml");
  try {
    (void)parse_sweep_block(Node(bad->entries.front().second, "sweep"));
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'max_outage_horizontal_error'"), std::string::npos) << e.what();
  }
  const TreePtr unknown = parse_yaml_text("sweep: {vary: {a: [1]}, varry: 1}\n", "b.yaml");
  EXPECT_THROW((void)parse_sweep_block(Node(unknown->entries.front().second, "sweep")), ConfigError);
}

TEST(SweepDefinition, Targets) {
  const SweepTarget t = parse_target_option("max_outage_horizontal_error=10m");
  EXPECT_DOUBLE_EQ(t.value, 10.0);
  EXPECT_TRUE(t.met_by(9.9));
  EXPECT_TRUE(t.met_by(10.0));
  EXPECT_FALSE(t.met_by(10.1));
  EXPECT_FALSE(t.met_by(std::nan("")));
  EXPECT_DOUBLE_EQ(parse_target_option("outage_2_horizontal_error=50 cm").value, 0.5);
  EXPECT_THROW((void)parse_target_option("max_outage_horizontal_error=10 s"), ConfigError);
  EXPECT_THROW((void)parse_target_option("mean_nis=6"), ConfigError);  // no better direction
  EXPECT_THROW((void)parse_target_option("speed=1"), ConfigError);
}

TEST(SweepTable, CrossingInterpolation) {
  // Linear: y = 2x crosses 1 at x = 0.5.
  EXPECT_DOUBLE_EQ(interpolate_crossing(0.0, 0.0, 2.0, 4.0, 1.0, false), 0.5);
  // Log-log: y = x^2 is a straight line in log-log; it crosses 25 at x = 5.
  EXPECT_NEAR(interpolate_crossing(1.0, 1.0, 10.0, 100.0, 25.0, true), 5.0, 1e-12);
}

TEST(SweepTable, CheapestPointIsTheWorstThatStillMeetsTheTarget) {
  const SweepDefinition d = combine_sweep(std::nullopt, {"imu.gyro.bias_instability.sigma=0.1 deg/h .. 10 deg/h, 3 log points"},
                                          {}, {"max_outage_horizontal_error=10 m"});
  std::vector<PointMetrics> m(3);
  const double e[] = {2.0, 5.0, 50.0};  // at 0.1, 1, 10 deg/h
  for (int i = 0; i < 3; ++i) {
    m[static_cast<std::size_t>(i)].outage_horizontal_error = {e[i]};
    m[static_cast<std::size_t>(i)].max_outage_horizontal_error = e[i];
  }
  const SweepTable t = build_table(d, m);
  EXPECT_EQ(t.cheapest, 1);
  ASSERT_EQ(t.targets.size(), 1u);
  // log-log between (1 deg/h, 5 m) and (10 deg/h, 50 m): slope 1, so 10 m at 2 deg/h.
  EXPECT_NEAR(t.targets[0].crossing, 2.0 * navmc::nav::units::deg_per_hour, 1e-9 * navmc::nav::units::deg_per_hour);
  const SweepColumn* mark = t.column("target");
  ASSERT_NE(mark, nullptr);
  EXPECT_EQ(mark->text, (std::vector<std::string>{"meets", "cheapest", ""}));
  const SweepColumn* x = t.column("imu.gyro.bias_instability.sigma");
  ASSERT_NE(x, nullptr);
  EXPECT_EQ(x->type, SweepColumn::Type::real);
  EXPECT_EQ(x->units, "rad/s");
  EXPECT_NE(table_csv(t).find("point,imu.gyro.bias_instability.sigma,final_horizontal_error"), std::string::npos);
  // A target on an outage the points do not have.
  const SweepDefinition bad = combine_sweep(std::nullopt, {"a=1,2,3"}, {}, {"outage_4_horizontal_error=1 m"});
  EXPECT_THROW((void)build_table(bad, m), ConfigError);
}

// ---------------------------------------------------------------- files

// Compares two HDF5 trees: every dataset bit for bit, every attribute except the
// times of writing and running.
void expect_same_tree(const h5::Group& a, const h5::Group& b, const std::string& where);

void expect_same_attrs(const h5::Object& a, const h5::Object& b, const std::string& where) {
  static const std::set<std::string> ignored{"created", "run_time", "trials_per_second"};
  ASSERT_EQ(a.attr_names(), b.attr_names()) << where;
  for (const std::string& k : a.attr_names()) {
    if (ignored.count(k)) continue;
    try {
      EXPECT_EQ(a.attr_strings(k), b.attr_strings(k)) << where << "@" << k;
    } catch (const h5::Error&) {
      const auto va = a.attr_doubles(k), vb = b.attr_doubles(k);
      ASSERT_EQ(va.size(), vb.size()) << where << "@" << k;
      EXPECT_EQ(std::memcmp(va.data(), vb.data(), va.size() * sizeof(double)), 0) << where << "@" << k;
    }
  }
}

void expect_same_tree(const h5::Group& a, const h5::Group& b, const std::string& where) {
  expect_same_attrs(a, b, where);
  ASSERT_EQ(a.children(), b.children()) << where;
  for (const std::string& name : a.children()) {
    const std::string path = where + "/" + name;
    if (a.is_group(name)) {
      expect_same_tree(a.open_group(name), b.open_group(name), path);
      continue;
    }
    const h5::Dataset da = a.open_dataset(name), db = b.open_dataset(name);
    expect_same_attrs(da, db, path);
    ASSERT_EQ(da.shape(), db.shape()) << path;
    if (da.is_integer()) {
      EXPECT_EQ(da.read_int64().data, db.read_int64().data) << path;
      continue;
    }
    try {
      const h5::Array xa = da.read(), xb = db.read();
      EXPECT_EQ(std::memcmp(xa.data.data(), xb.data.data(), xa.size() * sizeof(double)), 0) << path;
    } catch (const h5::Error&) {
      EXPECT_EQ(a.read_strings(name), b.read_strings(name)) << path;
    }
  }
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A 3-point sweep small enough to run three times: 2 min, a 30 s outage, 6 trials.
SweepCommand small_sweep(const fs::path& out) {
  SweepCommand c;
  c.scenario = kSource + "/scenarios/default.yaml";
  c.output = out.string();
  c.vary = {"imu.preset=industrial,tactical,navigation"};
  c.set = {"duration=2 min", "gnss.outages=[{start: 60 s, duration: 30 s}]"};
  c.target = {"max_outage_horizontal_error=5 m"};
  c.trials = 6;
  c.quiet = true;
  return c;
}

TEST(SweepFile, ResumedSweepEqualsUninterruptedOne) {
  const fs::path dir = scratch("resume");
  const fs::path full = dir / "full.h5", part = dir / "part.h5";

  ASSERT_EQ(cmd_sweep(small_sweep(full)), kExitOk);
  EXPECT_FALSE(fs::exists(sweep_partial_path(full.string())));
  EXPECT_TRUE(fs::exists(dir / "full.csv"));

  // Interrupted after one point: exit 130, no final file, the finished point readable.
  SweepCommand c = small_sweep(part);
  c.stop_after_points = 1;
  ASSERT_EQ(cmd_sweep(c), kExitInterrupted);
  EXPECT_FALSE(fs::exists(part));
  const fs::path partial = sweep_partial_path(part.string());
  ASSERT_TRUE(fs::exists(partial));
  {
    h5::File f = h5::File::open_read(partial);
    EXPECT_EQ(f.root().children(), std::vector<std::string>{"points"});
    EXPECT_EQ(f.root().open_group("points").children(), std::vector<std::string>{"000"});
    EXPECT_EQ(f.root().open_group("points/000").read("errors/position_ned/rms").shape,
              (h5::Shape{121, 3}));  // 2 min at 1 Hz, both ends
    EXPECT_EQ(f.root().attr_int64("complete"), 0);
  }
  // Without --resume the partial is not silently overwritten.
  EXPECT_EQ(cmd_sweep(small_sweep(part)), kExitBadInput);
  // A different definition cannot resume it.
  SweepCommand other = small_sweep(part);
  other.resume = true;
  other.trials = 7;
  EXPECT_EQ(cmd_sweep(other), kExitBadInput);

  c.stop_after_points = -1;
  c.resume = true;
  ASSERT_EQ(cmd_sweep(c), kExitOk);
  EXPECT_FALSE(fs::exists(partial));
  {
    h5::File a = h5::File::open_read(full), b = h5::File::open_read(part);
    expect_same_tree(a.root(), b.root(), "");
    EXPECT_EQ(b.root().attr_int64("complete"), 1);
  }
  EXPECT_EQ(slurp(dir / "full.csv"), slurp(dir / "part.csv"));

  // Resuming a complete sweep reruns nothing and re-tabulates it (here with a new target).
  SweepCommand again = small_sweep(part);
  again.resume = true;
  again.target = {"max_outage_horizontal_error=50 m"};
  ASSERT_EQ(cmd_sweep(again), kExitOk);
  {
    h5::File a = h5::File::open_read(full), b = h5::File::open_read(part);
    expect_same_tree(a.root().open_group("points"), b.root().open_group("points"), "/points");
    EXPECT_EQ(b.root().open_group("sweep").attr_strings("targets"),
              std::vector<std::string>{"max_outage_horizontal_error <= 50 m"});
  }
  if (!HasFailure()) remove_scratch(dir);
}

TEST(SweepFile, CovarianceSweepResumesAndNamesTheDominantSource) {
  // sweep.method covariance: each point one covariance analysis (the budget
  // layout); an interrupted sweep resumes to the same file, and a Monte-Carlo
  // partial cannot be resumed as a covariance sweep (the definition differs).
  const fs::path dir = scratch("covariance");
  const fs::path full = dir / "full.h5", part = dir / "part.h5";
  SweepCommand c = small_sweep(full);
  c.method = "covariance";
  ASSERT_EQ(cmd_sweep(c), kExitOk);
  {
    h5::File f = h5::File::open_read(full);
    EXPECT_TRUE(f.root().exists("points/000/budget/position_ned"));
    EXPECT_TRUE(f.root().exists("points/002/covariance/position_ned/true"));
    const auto cols = f.root().open_group("sweep/table").attr_strings("columns");
    EXPECT_NE(std::find(cols.begin(), cols.end(), "dominant_source"), cols.end());
    EXPECT_NE(std::find(cols.begin(), cols.end(), "dominant_source_share"), cols.end());
    // Every point has an outage: its error at the outage's end is the largest.
    const h5::Array m = f.root().read("sweep/table/max_outage_horizontal_error");
    const h5::Array fin = f.root().read("sweep/table/final_horizontal_error");
    for (std::size_t p = 0; p < 3; ++p) EXPECT_GT(m(p), fin(p)) << p;
    // The dominant source, recomputed here from each point's own groups: at
    // the epoch that ends the outage (the last before its end), the source of
    // /budget/position_ned with the largest N + E variance, and its share of
    // the true horizontal variance sigma_N^2 + sigma_E^2; the sources' N + E
    // variances add up to that total (docs/COVARIANCE.md).
    const std::vector<std::string> dominant = f.root().read_strings("sweep/table/dominant_source");
    const h5::Array share = f.root().read("sweep/table/dominant_source_share");
    ASSERT_EQ(dominant.size(), 3u);
    for (std::size_t p = 0; p < 3; ++p) {
      const h5::Group pt = f.root().open_group("points/00" + std::to_string(p));
      const h5::Array time = pt.read("time"), sd = pt.read("covariance/position_ned/true");
      std::size_t at = 0;
      while (at + 1 < time.size() && time(at + 1) < 90.0) ++at;  // the outage is [60 s, 90 s)
      ASSERT_GE(time(at), 60.0);
      const double total = sd(at, 0) * sd(at, 0) + sd(at, 1) * sd(at, 1);
      const h5::Group b = pt.open_group("budget/position_ned");
      double best = -1.0, sum = 0.0;
      std::string best_source;
      for (const std::string& src : b.attr_strings("sources")) {
        const h5::Array a = b.read(src);
        const double v = a(at, 0) + a(at, 1);
        sum += v;
        if (v > best) {
          best = v;
          best_source = src;
        }
      }
      EXPECT_NEAR(sum, total, 1e-9 * total) << "point " << p;
      EXPECT_EQ(dominant[p], best_source) << "point " << p;
      EXPECT_NEAR(share(p), best / total, 1e-12) << "point " << p;
      EXPECT_GT(share(p), 0.0);
      EXPECT_LE(share(p), 1.0 + 1e-12);
    }
  }
  SweepCommand i = small_sweep(part);
  i.method = "covariance";
  i.stop_after_points = 1;
  ASSERT_EQ(cmd_sweep(i), kExitInterrupted);
  SweepCommand wrong = small_sweep(part);
  wrong.resume = true;  // monte_carlo: not the definition of the partial
  EXPECT_EQ(cmd_sweep(wrong), kExitBadInput);
  i.stop_after_points = -1;
  i.resume = true;
  ASSERT_EQ(cmd_sweep(i), kExitOk);
  {
    h5::File a = h5::File::open_read(full), b = h5::File::open_read(part);
    expect_same_tree(a.root(), b.root(), "");
  }
  EXPECT_EQ(slurp(dir / "full.csv"), slurp(dir / "part.csv"));
  if (!HasFailure()) remove_scratch(dir);
}

// The points of a sweep as tasks, the way the MPI ranks run them (issue 22)
// but in one process: each from its payload alone (run_point_task, what a
// worker rank does), delivered last point first.
class ReversedTasks final : public navmc::engine::TaskScheduler {
 public:
  void run(std::size_t count, const std::function<std::string(std::size_t)>& payload,
           const std::function<std::string(std::size_t)>& /*local*/,
           const std::function<bool(std::size_t, std::string&&)>& on_result,
           const std::atomic<bool>* stop) const override {
    for (std::size_t k = count; k-- > 0;) {
      std::string bytes = run_point_task(payload(k), stop);
      if (bytes.empty() || !on_result(k, std::move(bytes))) return;
    }
  }
  [[nodiscard]] int processes() const override { return 2; }
};

struct TaskSchedulerScope {
  explicit TaskSchedulerScope(const navmc::engine::TaskScheduler* s) { set_task_scheduler(s); }
  ~TaskSchedulerScope() { set_task_scheduler(nullptr); }
};

TEST(SweepFile, PointsRunAsTasksEqualTheSweepRunHere) {
  // Monte Carlo (3 points > 2 processes) and covariance sweeps: the points
  // computed from their payloads and copied in from file images, in reverse
  // order, give the same file dataset for dataset and attribute for attribute;
  // a stop after one point keeps it for --resume, here without tasks.
  const fs::path dir = scratch("tasks");
  for (const char* method : {"monte_carlo", "covariance"}) {
    const fs::path here = dir / (std::string(method) + "-here.h5"), tasks = dir / (std::string(method) + "-tasks.h5"),
                   part = dir / (std::string(method) + "-part.h5");
    SweepCommand c = small_sweep(here);
    c.method = method;
    ASSERT_EQ(cmd_sweep(c), kExitOk) << method;
    const ReversedTasks reversed;
    {
      const TaskSchedulerScope scope(&reversed);
      SweepCommand t = c;
      t.output = tasks.string();
      ASSERT_EQ(cmd_sweep(t), kExitOk) << method;
      SweepCommand i = c;
      i.output = part.string();
      i.stop_after_points = 1;
      ASSERT_EQ(cmd_sweep(i), kExitInterrupted) << method;
      h5::File f = h5::File::open_read(sweep_partial_path(part.string()));
      EXPECT_EQ(f.root().open_group("points").children(), std::vector<std::string>{"002"}) << method;
    }
    SweepCommand r = c;
    r.output = part.string();
    r.resume = true;
    ASSERT_EQ(cmd_sweep(r), kExitOk) << method;
    h5::File a = h5::File::open_read(here), b = h5::File::open_read(tasks), p = h5::File::open_read(part);
    expect_same_tree(a.root(), b.root(), "");
    expect_same_tree(a.root(), p.root(), "");
    EXPECT_EQ(slurp(dir / (std::string(method) + "-here.csv")), slurp(dir / (std::string(method) + "-tasks.csv")));
  }
  if (!HasFailure()) remove_scratch(dir);
}

TEST(SweepFile, EveryPointIsValidatedBeforeAnyRuns) {
  const fs::path dir = scratch("validate");
  SweepCommand c = small_sweep(dir / "bad.h5");
  c.vary = {"imu.preset=tactical,navigation,tactcal"};
  testing::internal::CaptureStderr();
  EXPECT_EQ(cmd_sweep(c), kExitBadInput);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("sweep point 2"), std::string::npos) << err;
  EXPECT_NE(err.find("imu.preset"), std::string::npos) << err;
  EXPECT_NE(err.find("did you mean 'tactical'"), std::string::npos) << err;
  EXPECT_TRUE(fs::is_empty(dir));  // nothing written

  c.vary = {"imu.gyro.bias_instabilty.sigma=1 deg/h,2 deg/h"};
  EXPECT_EQ(cmd_sweep(c), kExitBadInput);
  c.vary = {"imu.gyro.bias_instability.sigma=1 deg/h,2 m"};
  EXPECT_EQ(cmd_sweep(c), kExitBadInput);
  c.vary = {"imu.preset=tactical"};
  c.target = {"outage_1_horizontal_error=1 m"};  // the scenario has one outage (0)
  EXPECT_EQ(cmd_sweep(c), kExitBadInput);
  EXPECT_TRUE(fs::is_empty(dir));
  if (!HasFailure()) remove_scratch(dir);
}

// ---------------------------------------------------------------- physics

// The IMU-grade trade study, shrunk to 5 min and 30 trials: the error at the end
// of the 60 s outage must fall with every step of grade, consumer -> industrial ->
// tactical -> navigation, and by more than a factor of 10 end to end.
//
// Margin: an ensemble RMS over N trials has a relative standard error of at most
// 1/sqrt(2N) (one error component dominant: chi with N degrees of freedom), so the
// log of a ratio of two independent such RMS values has a standard error of at most
// 1/sqrt(N). Each step must fall by more than 3 of those, and the end-to-end ratio
// must exceed 10 by as much. (The points share their random numbers, which only
// makes the ratios less noisy.)
TEST(SweepPhysics, OutageErrorFallsWithImuGradeByMoreThanTenTimes) {
  const fs::path dir = scratch("grade");
  SweepCommand c;
  c.scenario = kSource + "/scenarios/trade-imu-grade.yaml";
  c.output = (dir / "grade.h5").string();
  c.trials = 30;
  // The outage (240-300 s) still ends with the run. The plain 15-state
  // filter the study shipped with: the grades' errors are the subject here,
  // not the filter's honesty, and it is 3x cheaper under the sanitizers.
  c.set = {"duration=5 min", "filter.states=biases", "filter.bias_model=random_walk", "filter.consider=[]"};
  c.quiet = true;
  ASSERT_EQ(cmd_sweep(c), kExitOk);

  h5::File f = h5::File::open_read(dir / "grade.h5");
  const h5::Group table = f.root().open_group("sweep/table");
  EXPECT_EQ(table.attr_strings("varied"), std::vector<std::string>{"imu.preset"});
  EXPECT_EQ(table.read_strings("imu.preset"),
            (std::vector<std::string>{"consumer", "industrial", "tactical", "navigation"}));
  EXPECT_EQ(f.root().open_group("points").children(), (std::vector<std::string>{"000", "001", "002", "003"}));
  const h5::Array e = table.read("max_outage_horizontal_error");
  const h5::Int64Array diverged = table.read_int64("diverged_trials");
  ASSERT_EQ(e.size(), 4u);
  for (std::size_t p = 0; p < 4; ++p) {
    const double n = static_cast<double>(30 - diverged.data[p]);
    ASSERT_GE(n, 27.0) << "point " << p << ": too many diverged trials";
    EXPECT_EQ(table.read("outage_0_horizontal_error")(p), e(p));  // one outage
  }
  const double step_margin = 3.0 / std::sqrt(27.0);
  for (std::size_t p = 0; p + 1 < 4; ++p)
    EXPECT_GT(std::log(e(p) / e(p + 1)), step_margin) << "grade step " << p << ": " << e(p) << " m -> " << e(p + 1) << " m";
  EXPECT_GT(std::log(e(0) / e(3)), std::log(10.0) + step_margin) << e(0) << " m -> " << e(3) << " m";

  // The scenario's target (10 m): the marked point meets it and is the worst that does.
  const h5::Group sweep = f.root().open_group("sweep");
  const std::int64_t cheapest = sweep.attr_int64("cheapest_point");
  for (std::size_t p = 0; p < 4; ++p) {
    if (e(p) <= 10.0) {
      ASSERT_GE(cheapest, 0);
      EXPECT_LE(e(p), e(static_cast<std::size_t>(cheapest)));
    }
  }
  if (cheapest >= 0) {
    EXPECT_EQ(table.read_strings("target")[static_cast<std::size_t>(cheapest)], "cheapest");
  }
  f.close();
  if (!HasFailure()) remove_scratch(dir);
}

}  // namespace
