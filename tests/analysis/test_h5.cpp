// HDF5 layer: round trips, the run layout against an independent recomputation from the
// per-trial data in the same file, errors, and atomic replacement.
#include <gtest/gtest.h>
#include <hdf5.h>  // the files are also inspected with HDF5 itself (filters, hsize_t)
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

#include "analysis/io/h5.hpp"
#include "analysis/io/run_file.hpp"
#include "analysis/io/temp_file.hpp"
#include "analysis/metrics/consistency.hpp"
#include "tests/analysis/run_fixture.hpp"

namespace {

namespace fs = std::filesystem;

/// The scratch directory of this process, removed at exit unless NAVMC_KEEP_TEST_FILES is set.
const fs::path& scratch_root() {
  struct Root {
    fs::path path = fs::temp_directory_path() / ("navmc_test_h5_" + std::to_string(::getpid()));
    ~Root() {
      std::error_code ec;
      if (std::getenv("NAVMC_KEEP_TEST_FILES") == nullptr) fs::remove_all(path, ec);
    }
  };
  static const Root root;
  return root.path;
}
using namespace navmc::analysis;
using namespace navmc::analysis::h5;

fs::path scratch(const std::string& name) {
  const fs::path dir = scratch_root();
  fs::create_directories(dir);
  return dir / name;
}

TEST(H5, DatasetsAndAttributesRoundTrip) {
  const fs::path path = scratch("roundtrip.h5");
  {
    File f = File::create(path);
    Group& root = f.root();
    root.set_attr("text", "héllo");
    root.set_attr("pi", 3.25);
    root.set_attr("count", std::int64_t{-7});
    root.set_attr("seed", std::uint64_t{18446744073709551615ull});
    root.set_attr("names", std::vector<std::string>{"a", "bc"});
    root.set_attr("pi", 3.5);  // replaces
    const std::vector<double> v = {1, 2, 3, 4, 5, 6};
    root.write("one", v);
    root.write("two", v.data(), {2, 3});
    Dataset three = root.write("deep/er/three", v.data(), {1, 2, 3});
    three.set_attr("units", "m");
    root.write_int64("ints", std::vector<std::int64_t>{-1, 0, 5});
    root.write("empty", nullptr, {0, 2});
    DatasetOptions packed{{4, 3}, 6, true};
    std::vector<double> big(1000 * 3);
    for (std::size_t i = 0; i < big.size(); ++i) big[i] = std::sin(0.01 * i);
    root.write("packed", big.data(), {1000, 3}, packed);
    AppendableDataset app = root.create_appendable("rows", {2, 3}, {{}, 4, true});
    for (int r = 0; r < 5; ++r) {
      std::vector<double> row(6, r);
      row[5] = -r;
      app.append(row.data());
    }
    EXPECT_EQ(app.rows(), 5u);
    f.close();
  }
  File f = File::open_read(path);
  const Group& root = f.root();
  EXPECT_EQ(root.attr_string("text"), "héllo");
  EXPECT_EQ(root.attr_double("pi"), 3.5);
  EXPECT_EQ(root.attr_int64("count"), -7);
  EXPECT_EQ(root.attr_uint64("seed"), 18446744073709551615ull);
  EXPECT_EQ(root.attr_strings("names"), (std::vector<std::string>{"a", "bc"}));
  EXPECT_TRUE(root.exists("deep/er/three"));
  EXPECT_FALSE(root.exists("deep/nothing/three"));
  EXPECT_TRUE(root.is_group("deep/er"));
  EXPECT_TRUE(root.is_dataset("one"));
  EXPECT_FALSE(root.is_dataset("deep"));
  const Array two = root.read("two");
  ASSERT_EQ(two.shape, (Shape{2, 3}));
  EXPECT_EQ(two(1, 0), 4.0);  // row-major
  const Array three = root.read("deep/er/three");
  ASSERT_EQ(three.shape, (Shape{1, 2, 3}));
  EXPECT_EQ(three(0, 1, 2), 6.0);
  EXPECT_EQ(root.open_dataset("deep/er/three").attr_string("units"), "m");
  EXPECT_EQ(root.read_int64("ints").data, (std::vector<std::int64_t>{-1, 0, 5}));
  EXPECT_EQ(root.read("empty").shape, (Shape{0, 2}));
  const Array packed = root.read("packed");
  EXPECT_EQ(packed(999, 2), std::sin(0.01 * 2999));
  const Array rows = root.read("rows");
  ASSERT_EQ(rows.shape, (Shape{5, 2, 3}));
  EXPECT_EQ(rows(3, 1, 2), -3.0);
  EXPECT_EQ(rows(4, 0, 0), 4.0);
  // Compression is really applied when the filter exists.
  if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0) {
    const Dataset d = root.open_dataset("packed");
    const hid_t dcpl = H5Dget_create_plist(d.id());
    EXPECT_EQ(H5Pget_nfilters(dcpl), 2);  // shuffle + deflate
    H5Pclose(dcpl);
  }
  const std::vector<std::string> children = root.children();
  EXPECT_EQ(children, (std::vector<std::string>{"deep", "empty", "ints", "one", "packed", "rows", "two"}));
}

TEST(H5, ErrorsNameTheFileAndTheObject) {
  const fs::path missing = scratch("does_not_exist.h5");
  try {
    (void)File::open_read(missing);
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  }
  const fs::path path = scratch("errors.h5");
  File f = File::create(path);
  f.root().write("x", std::vector<double>{1.0});
  try {
    (void)f.root().read("nothing/here");
    FAIL() << "no exception";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("/nothing/here"), std::string::npos) << what;
    EXPECT_NE(what.find(path.string()), std::string::npos) << what;
  }
  EXPECT_THROW(f.root().write("x", std::vector<double>{2.0}), Error);  // exists
  EXPECT_THROW((void)f.root().attr_double("absent"), Error);
  EXPECT_THROW((void)File::create(path, /*overwrite=*/false), Error);
}

TEST(H5, AtomicFileReplacesOnlyOnCommit) {
  const fs::path target = scratch("atomic.h5");
  fs::remove(target);
  {
    AtomicFile a(target);
    a.root().set_attr("version", std::int64_t{1});
    EXPECT_TRUE(fs::exists(a.temp_path()));
    EXPECT_EQ(a.temp_path().string(), target.string() + ".tmp." + std::to_string(::getpid()));
    EXPECT_FALSE(fs::exists(target));
  }  // not committed
  EXPECT_FALSE(fs::exists(target));
  EXPECT_FALSE(fs::exists(target.string() + ".tmp." + std::to_string(::getpid())));

  {
    AtomicFile a(target);
    a.root().set_attr("version", std::int64_t{1});
    a.commit();
  }
  EXPECT_EQ(File::open_read(target).root().attr_int64("version"), 1);
  {
    AtomicFile b(target);
    b.root().set_attr("version", std::int64_t{2});
    // The old target is intact while the new one is being written.
    EXPECT_EQ(File::open_read(target).root().attr_int64("version"), 1);
  }  // abandoned
  EXPECT_EQ(File::open_read(target).root().attr_int64("version"), 1);
  {
    AtomicFile c(target);
    c.root().set_attr("version", std::int64_t{3});
    Group g = c.root().create_group("open/at/commit");  // still open when committing
    g.set_attr("x", 1.0);
    c.commit();
  }
  EXPECT_EQ(File::open_read(target).root().attr_int64("version"), 3);
  EXPECT_TRUE(File::open_read(target).root().is_group("open/at/commit"));
}

// The documented run layout, checked against statistics recomputed here from the
// per-trial data (/trials/<q>) read back from the same file.
TEST(H5, RunLayoutMatchesRecomputationFromTrials) {
  const fs::path path = scratch("run.h5");
  const test_support::SmallRun run = test_support::write_small_run(path);
  const EnsembleLayout& L = run.layout;
  const int K = L.epochs();

  File f = File::open_read(path);
  const Group& root = f.root();
  // Root attributes.
  EXPECT_EQ(root.attr_string("navmc_version"), "0.1.0-test");
  EXPECT_NE(root.attr_string("scenario").find("name: small test run"), std::string::npos);
  EXPECT_EQ(root.attr_int64("trials"), run.trials_ok);
  EXPECT_EQ(root.attr_int64("trials_requested"), run.trials_total);
  EXPECT_EQ(root.attr_int64("complete"), 1);
  EXPECT_EQ(root.attr_uint64("seed"), 42u);
  EXPECT_EQ(root.attr_string("created").size(), 20u);  // YYYY-MM-DDTHH:MM:SSZ
  EXPECT_EQ(root.attr_string("preset"), "navigation");
  // Time and outages.
  const Array time = root.read("time");
  ASSERT_EQ(time.shape, (Shape{static_cast<hsize_t>(K)}));
  EXPECT_EQ(time(K - 1), L.time.back());
  const Array outages = root.read("outages");
  ASSERT_EQ(outages.shape, (Shape{1, 2}));
  EXPECT_EQ(outages(0, 1), 3.0);

  // Per-trial data: N x K x m, including the diverged trial; statuses tell which.
  const Int64Array status = root.read_int64("trials/status");
  const Int64Array index = root.read_int64("trials/trial");
  ASSERT_EQ(status.shape, (Shape{static_cast<hsize_t>(run.trials_total)}));
  for (int t = 0; t < run.trials_total; ++t) EXPECT_EQ(index.data[t], t);

  for (const GroupLayout& g : L.groups) {
    const Array trials = root.read("trials/" + g.name);
    ASSERT_EQ(trials.shape, (Shape{static_cast<hsize_t>(run.trials_total),
                                   static_cast<hsize_t>(K), static_cast<hsize_t>(g.dim)}));
    const Group q = root.open_group("errors/" + g.name);
    EXPECT_EQ(q.attr_string("units"), g.units);
    const char* names[] = {"mean", "std", "rms", "sigma"};
    Array stats[4];
    for (int s = 0; s < 4; ++s) {
      const Dataset d = q.open_dataset(names[s]);
      EXPECT_EQ(d.attr_string("units"), g.units) << g.name << "/" << names[s];
      stats[s] = d.read();
      ASSERT_EQ(stats[s].shape, (Shape{static_cast<hsize_t>(K), static_cast<hsize_t>(g.dim)}));
    }
    for (int k = 0; k < K; ++k) {
      for (int i = 0; i < g.dim; ++i) {
        double sum = 0, sum2 = 0;
        int n = 0;
        for (int t = 0; t < run.trials_total; ++t) {
          if (status.data[t] != 0) continue;
          const double e = trials(t, k, i);
          sum += e;
          sum2 += e * e;
          ++n;
        }
        const double mean = sum / n;
        double ss = 0;
        for (int t = 0; t < run.trials_total; ++t)
          if (status.data[t] == 0) ss += (trials(t, k, i) - mean) * (trials(t, k, i) - mean);
        const double scale = std::sqrt(sum2 / n);
        EXPECT_NEAR(stats[0](k, i), mean, 1e-13 * scale);
        EXPECT_NEAR(stats[1](k, i), std::sqrt(ss / (n - 1)), 1e-13 * scale);
        EXPECT_NEAR(stats[2](k, i), std::sqrt(sum2 / n), 1e-13 * scale);
        EXPECT_GT(stats[3](k, i), 0.0);
      }
    }
  }
  EXPECT_EQ(root.open_group("errors/position_ned").attr_strings("axes"),
            (std::vector<std::string>{"N", "E", "D"}));
  EXPECT_EQ(root.read("errors/accel_cross_coupling/rms").shape, (Shape{static_cast<hsize_t>(K), 6}));

  // Consistency datasets and their bounds.
  for (const NeesLayout& b : L.nees) {
    const Dataset d = root.open_dataset("consistency/" + b.name);
    EXPECT_EQ(d.shape(), (Shape{static_cast<hsize_t>(K)}));
    EXPECT_EQ(d.attr_int64("dof"), b.dof);
    const Interval ref = anees_interval(run.trials_ok, b.dof);
    EXPECT_EQ(d.attr_double("lower95"), ref.lower);
    EXPECT_EQ(d.attr_double("upper95"), ref.upper);
  }
  const Dataset nis = root.open_dataset("consistency/nis");
  EXPECT_EQ(nis.shape(), (Shape{static_cast<hsize_t>(run.nis_slots)}));
  EXPECT_EQ(nis.attr_int64("dof"), L.nis_dof);
  EXPECT_EQ(nis.attr_double("upper95"), anees_interval(run.trials_ok, L.nis_dof).upper);
  EXPECT_EQ(root.read("consistency/nis_time").shape, (Shape{static_cast<hsize_t>(run.nis_slots)}));

  // Diverged trials.
  const Int64Array dv = root.read_int64("diverged");
  ASSERT_EQ(dv.shape, (Shape{1, 2}));
  EXPECT_EQ(dv.data[0], run.diverged_trial);
  EXPECT_EQ(dv.data[1], run.diverged_epoch);
  EXPECT_EQ(status.data[run.diverged_trial], 1);

  // Summary round trip; CEP from the per-trial final errors in the file.
  const RunSummary s = read_summary(root.open_group("summary"));
  EXPECT_EQ(s.trials, run.trials_ok);
  EXPECT_EQ(s.diverged_trials, 1);
  EXPECT_EQ(s.run_time, 1.25);
  EXPECT_EQ(s.final_horizontal_rms, run.summary.final_horizontal_rms);
  EXPECT_EQ(s.mean_nis, run.summary.mean_nis);
  ASSERT_EQ(s.nees_inside_share.size(), L.nees.size());
  const Array pos = root.read("trials/position_ned");
  std::vector<double> final_h;
  for (int t = 0; t < run.trials_total; ++t)
    if (status.data[t] == 0) final_h.push_back(std::hypot(pos(t, K - 1, 0), pos(t, K - 1, 1)));
  EXPECT_EQ(s.cep50, empirical_quantile(final_h, 0.5));
  EXPECT_EQ(s.cep95, empirical_quantile(final_h, 0.95));
}

// One naming rule for every temporary file (AtomicFile, the sweep's copies, the
// MPI stop handler's search): <target>.tmp.<pid>.
TEST(TempFile, TargetPlusDotTmpDotPid) {
  const std::string pid = std::to_string(::getpid());
  EXPECT_EQ(navmc::analysis::io::temp_suffix(), ".tmp." + pid);
  EXPECT_EQ(navmc::analysis::io::temp_path_for("/a/b/run.h5"), fs::path("/a/b/run.h5.tmp." + pid));
  const fs::path target = scratch("named.h5");
  AtomicFile a(target);
  EXPECT_EQ(a.temp_path(), navmc::analysis::io::temp_path_for(target));
}

TEST(H5, GroupRemoveUnlinksAChild) {
  const fs::path path = scratch("remove.h5");
  File f = File::create(path);
  f.root().write("kept", std::vector<double>{1.0});
  f.root().create_group("gone/deeper").write("x", std::vector<double>{2.0});
  f.root().remove("gone");
  EXPECT_EQ(f.root().children(), (std::vector<std::string>{"kept"}));
  try {
    f.root().remove("gone");
    ADD_FAILURE() << "removed a missing child";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "HDF5: cannot remove 'gone' from '" + path.string() + "'");
  }
}

TEST(H5, InMemoryImageCopiesIntoAFileOnDisk) {
  // A sweep point run on another MPI rank travels as the image of an in-memory
  // file; rank 0 copies its group into the sweep file. Every value, shape,
  // integer type and attribute must arrive as written.
  std::string bytes;
  {
    File mem = File::create_in_memory("point in memory");
    Group g = mem.root().create_group("point");
    g.set_attr("sweep_point", std::int64_t{7});
    g.set_attr("labels", std::vector<std::string>{"imu.preset=tactical"});
    const double rows[6] = {1.0, -0.0, 3.5, std::nan(""), 1e-300, 6.0};
    g.create_group("errors").write("rms", rows, Shape{2, 3}).set_attr("units", "m");
    g.write_int64("count", std::vector<std::int64_t>{5, -9});
    bytes = mem.image();
    EXPECT_FALSE(fs::exists("point in memory"));  // no file on disk
  }
  ASSERT_GT(bytes.size(), 0U);
  const fs::path path = scratch("copied.h5");
  {
    File image = File::open_image(bytes, "the image");
    File f = File::create(path);
    Group points = f.root().create_group("points");
    image.root().copy_to("point", points, "007");
    f.close();
  }
  {
  File f = File::open_read(path);
  const Group g = f.root().open_group("points/007");
  EXPECT_EQ(g.attr_int64("sweep_point"), 7);
  EXPECT_EQ(g.attr_strings("labels"), std::vector<std::string>{"imu.preset=tactical"});
  const Array rms = g.read("errors/rms");
  ASSERT_EQ(rms.shape, (Shape{2, 3}));
  EXPECT_EQ(rms.data[0], 1.0);
  EXPECT_TRUE(std::signbit(rms.data[1]));
  EXPECT_TRUE(std::isnan(rms.data[3]));
  EXPECT_EQ(rms.data[4], 1e-300);
  EXPECT_EQ(g.open_dataset("errors/rms").attr_string("units"), "m");
  EXPECT_TRUE(g.open_dataset("count").is_integer());
  EXPECT_EQ(g.read_int64("count").data, (std::vector<std::int64_t>{5, -9}));
  }
  // A copy onto an existing name, or from a missing one, is an error naming both files.
  File image = File::open_image(bytes, "the image");
  File again = File::open_read_write(path);
  Group points = again.root().open_group("points");
  EXPECT_THROW(image.root().copy_to("point", points, "007"), Error);
  EXPECT_THROW(image.root().copy_to("missing", points, "008"), Error);
}

}  // namespace
