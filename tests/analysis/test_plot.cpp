// Runs analysis/plot/navmc_plot.py on files written by the C++ writer and checks the
// PNGs it produces. Skipped (with a message) when no Python with h5py and matplotlib.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/io/h5.hpp"
#include "tests/analysis/run_fixture.hpp"

namespace {

namespace fs = std::filesystem;

/// The scratch directory of this process, removed at exit unless NAVMC_KEEP_TEST_FILES is set.
const fs::path& scratch_root() {
  struct Root {
    fs::path path = fs::temp_directory_path() / ("navmc_test_plot_" + std::to_string(::getpid()));
    ~Root() {
      std::error_code ec;
      if (std::getenv("NAVMC_KEEP_TEST_FILES") == nullptr) fs::remove_all(path, ec);
    }
  };
  static const Root root;
  return root.path;
}
using namespace navmc::analysis;

const std::string script = std::string(NAVMC_SOURCE_DIR) + "/analysis/plot/navmc_plot.py";

fs::path scratch_dir(const std::string& name) {
  const fs::path dir = scratch_root() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

int run(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The first of /usr/bin/python3, python3 that imports h5py and matplotlib; empty if none.
const std::string& python() {
  static const std::string found = [] {
    for (const std::string candidate : {"/usr/bin/python3", "python3"}) {
      if (run(candidate + " -c 'import h5py, matplotlib' > /dev/null 2>&1") == 0) return candidate;
    }
    return std::string();
  }();
  return found;
}

#define REQUIRE_PYTHON()                                                                     \
  if (python().empty())                                                                      \
  GTEST_SKIP() << "no Python 3 with h5py and matplotlib (tried /usr/bin/python3, python3); " \
                  "install python3-h5py and python3-matplotlib to run the plot test"

std::set<std::string> pngs_in(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.path().extension() == ".png") {
      EXPECT_GT(fs::file_size(e.path()), 1000u) << e.path();
      out.insert(fs::relative(e.path(), dir).string());
    }
  }
  return out;
}

TEST(Plot, RunFileGivesOnePngPerGroupPlusConsistency) {
  REQUIRE_PYTHON();
  const fs::path dir = scratch_dir("run");
  const fs::path file = dir / "run.h5";
  (void)test_support::write_small_run(file);
  const fs::path out = dir / "png";
  ASSERT_EQ(run(python() + " " + script + " " + file.string() + " -o " + out.string() + " > " +
                (dir / "stdout.txt").string() + " 2> " + (dir / "stderr.txt").string()),
            0)
      << read_text(dir / "stderr.txt");
  const std::set<std::string> expected = {"position_ned.png", "velocity_ned.png",
                                          "attitude_ned.png", "accel_bias.png",
                                          "accel_cross_coupling.png", "nees.png", "nis.png"};
  EXPECT_EQ(pngs_in(out), expected);
  // Every PNG is listed on standard output.
  const std::string listed = read_text(dir / "stdout.txt");
  for (const std::string& name : expected) EXPECT_NE(listed.find(name), std::string::npos) << name;
}

TEST(Plot, AllanFile) {
  REQUIRE_PYTHON();
  const fs::path dir = scratch_dir("allan");
  const fs::path file = dir / "allan.h5";
  {
    h5::File f = h5::File::create(file);
    std::vector<double> tau, adev, theory;
    for (int j = 0; j < 12; ++j) tau.push_back(0.01 * std::pow(2.0, j));
    for (double t : tau)
      for (int i = 0; i < 3; ++i) {
        theory.push_back(1e-4 / std::sqrt(t));
        adev.push_back(1e-4 / std::sqrt(t) * (1.0 + 0.02 * i));
      }
    f.root().set_attr("scenario", "name: allan check\n");
    f.root().write("tau", tau);
    for (const char* sensor : {"gyro", "accel"}) {
      h5::Group g = f.root().create_group(sensor);
      g.write("adev", adev.data(), {tau.size(), 3}).set_attr("units",
                                                            sensor[0] == 'g' ? "rad/s" : "m/s^2");
      g.write("theory", theory.data(), {tau.size(), 3});
    }
  }
  ASSERT_EQ(run(python() + " " + script + " " + file.string() + " -o " + (dir / "png").string() +
                " > /dev/null"),
            0);
  EXPECT_EQ(pngs_in(dir / "png"), (std::set<std::string>{"allan_gyro.png", "allan_accel.png"}));
}

TEST(Plot, SweepFileWithCategoricalAndNumericParameters) {
  REQUIRE_PYTHON();
  const fs::path dir = scratch_dir("sweep");
  const fs::path file = dir / "sweep.h5";
  const fs::path point = dir / "point.h5";
  (void)test_support::write_small_run(point, 20);
  {
    h5::File f = h5::File::create(file);
    f.root().set_attr("name", "grade sweep");
    h5::Group table = f.root().create_group("sweep/table");
    table.set_attr("varied", std::vector<std::string>{"gps_rate", "preset"});
    std::vector<double> rate, horizontal, share;
    std::vector<std::int64_t> index;
    const char* presets[] = {"consumer", "tactical", "navigation"};
    std::vector<std::string> preset_names;
    for (int p = 0; p < 3; ++p)
      for (double r : {0.1, 1.0, 10.0}) {
        rate.push_back(r);
        horizontal.push_back(10.0 / (p + 1) / std::sqrt(r));
        share.push_back(0.9 + 0.01 * p);
        index.push_back(static_cast<std::int64_t>(index.size()));
        preset_names.push_back(presets[p]);
      }
    table.write("gps_rate", rate).set_attr("units", "Hz");
    table.write("final_horizontal_rms", horizontal).set_attr("units", "m");
    table.write("nees_position_inside_share", share);
    table.write_int64("point", index);
    table.write_strings("preset", preset_names);
    f.root().create_group("points/000").set_attr("note", "see point.h5");
  }
  ASSERT_EQ(run(python() + " " + script + " " + file.string() + " -o " + (dir / "png").string() +
                " > /dev/null"),
            0);
  EXPECT_EQ(pngs_in(dir / "png"), (std::set<std::string>{"sweep_final_horizontal_rms.png",
                                                         "sweep_nees_position_inside_share.png"}));
  // Categorical first parameter (a preset name) also works.
  {
    h5::File f = h5::File::open_read_write(file);
    f.root().open_group("sweep/table").set_attr("varied", std::vector<std::string>{"preset", "gps_rate"});
  }
  ASSERT_EQ(run(python() + " " + script + " " + file.string() + " -o " + (dir / "png2").string() +
                " > /dev/null"),
            0);
  EXPECT_EQ(pngs_in(dir / "png2").size(), 2u);
}

// The optional /gnss group of a run file (geometry on the truth): a hand-built sky of six
// satellites over 40 epochs, one never visible, with 3 satellites at epochs 15..19.
void add_gnss_group(const fs::path& file) {
  constexpr double deg = 3.14159265358979323846 / 180.0;
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  constexpr std::size_t M = 40, S = 6;
  const std::vector<std::int64_t> ids = {2, 5, 9, 14, 21, 30};
  // Per satellite: azimuth and elevation [deg] at the first and the last epoch.
  const double track[S][4] = {{10, 70, 60, 50},   {120, 40, 150, 20}, {200, 30, 230, 60},
                              {300, 15, 320, 5},  {250, 5, 240, 25},  {90, -20, 100, -10}};
  auto visible = [](std::size_t k, std::size_t s) {
    const bool masked = k >= 15 && k < 20;  // 0.5 s behind an obstacle
    switch (s) {
      case 1: return !masked;
      case 3: return k < 30;  // sets
      case 4: return k >= 10 && !masked;  // rises
      case 5: return false;  // below the horizon throughout
      default: return true;
    }
  };
  std::vector<double> time, az(M * S, nan), el(M * S, nan), dop(M * 5, nan);
  std::vector<std::int64_t> count;
  for (std::size_t k = 0; k < M; ++k) {
    time.push_back(0.1 * static_cast<double>(k));
    const double f = static_cast<double>(k) / (M - 1);
    Eigen::MatrixXd G(0, 4);
    for (std::size_t s = 0; s < S; ++s) {
      if (!visible(k, s)) continue;
      const double a = (track[s][0] + f * (track[s][2] - track[s][0])) * deg;
      const double e = (track[s][1] + f * (track[s][3] - track[s][1])) * deg;
      az[k * S + s] = a;
      el[k * S + s] = e;
      G.conservativeResize(G.rows() + 1, 4);
      G.row(G.rows() - 1) << -std::cos(e) * std::sin(a), -std::cos(e) * std::cos(a), -std::sin(e), 1.0;
    }
    count.push_back(G.rows());
    if (G.rows() >= 4) {  // ENU + clock: GDOP, PDOP, HDOP, VDOP, TDOP
      const Eigen::Matrix4d H = (G.transpose() * G).inverse();
      const double dops[5] = {std::sqrt(H.trace()), std::sqrt(H(0, 0) + H(1, 1) + H(2, 2)),
                              std::sqrt(H(0, 0) + H(1, 1)), std::sqrt(H(2, 2)), std::sqrt(H(3, 3))};
      for (int j = 0; j < 5; ++j) dop[k * 5 + j] = dops[j];
    }
  }
  EXPECT_EQ(count[17], 3);  // the epochs that must be shaded
  h5::File f = h5::File::open_read_write(file);
  h5::Group g = f.root().create_group("gnss");
  g.write("time", time).set_attr("units", "s");
  // The writer stores int32; this wrapper writes int64 (the script reads any integer type).
  g.write_int64("satellites", count);
  g.write("dop", dop.data(), {M, 5})
      .set_attr("columns", std::vector<std::string>{"GDOP", "PDOP", "HDOP", "VDOP", "TDOP"});
  g.write_int64("satellite_ids", ids);
  g.write("azimuth", az.data(), {M, S}).set_attr("units", "rad");
  g.write("elevation", el.data(), {M, S}).set_attr("units", "rad");
}

TEST(Plot, GnssGroupGivesDopAndSkyFigures) {
  REQUIRE_PYTHON();
  const fs::path dir = scratch_dir("gnss");
  const std::set<std::string> base = {"position_ned.png", "velocity_ned.png",
                                      "attitude_ned.png", "accel_bias.png",
                                      "accel_cross_coupling.png", "nees.png", "nis.png"};
  const std::set<std::string> gnss = {"gnss_dop.png", "gnss_sky.png"};
  auto plot = [&](const fs::path& file, const std::string& name) {
    EXPECT_EQ(run(python() + " " + script + " " + file.string() + " -o " +
                  (dir / name).string() + " > " + (dir / (name + ".out")).string() + " 2> " +
                  (dir / (name + ".err")).string()),
              0)
        << read_text(dir / (name + ".err"));
    return pngs_in(dir / name);
  };
  // Without /gnss: today's figures, no GNSS ones.
  const fs::path plain = dir / "plain.h5";
  (void)test_support::write_small_run(plain);
  const std::set<std::string> without = plot(plain, "plain");
  EXPECT_EQ(without, base);
  for (const std::string& name : gnss) EXPECT_EQ(without.count(name), 0u) << name;

  // With /gnss: the same figures plus the DOP and sky figures, non-empty and listed.
  const fs::path with = dir / "gnss.h5";
  (void)test_support::write_small_run(with);
  add_gnss_group(with);
  std::set<std::string> expected = base;
  expected.insert(gnss.begin(), gnss.end());
  EXPECT_EQ(plot(with, "with"), expected);
  const std::string listed = read_text(dir / "with.out");
  for (const std::string& name : gnss) {
    ASSERT_TRUE(fs::exists(dir / "with" / name)) << name;
    EXPECT_GT(fs::file_size(dir / "with" / name), 0u) << name;
    EXPECT_NE(listed.find(name), std::string::npos) << name;
  }
}

// The script names the missing package and exits with status 3. A stub module that
// raises ImportError, found first on PYTHONPATH, plays the missing package.
TEST(Plot, MissingPackageIsReported) {
  REQUIRE_PYTHON();
  for (const std::string package : {"h5py", "matplotlib"}) {
    const fs::path dir = scratch_dir("missing_" + package);
    std::ofstream(dir / (package + ".py")) << "raise ImportError('hidden by the test')\n";
    const fs::path err = dir / "stderr.txt";
    const int code = run("PYTHONPATH=" + dir.string() + " " + python() + " " + script +
                         " nothing.h5 > /dev/null 2> " + err.string());
    EXPECT_EQ(code, 3) << package;
    EXPECT_NE(read_text(err).find("navmc plot: missing Python package python3-" + package +
                                  " (apt-get install python3-" + package + ")"),
              std::string::npos)
        << read_text(err);
  }
}

}  // namespace
