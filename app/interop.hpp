// Interop (issue 21): one trial's data in the text formats peers read
// (`navmc export`), and navmc's filter on recorded data in those formats
// (`navmc replay`). Formats (README "Interop: export and replay"):
//   kf-gins  KF-GINS (i2Nav-WHU, commit f39bc2e of 2023) text files, whitespace separated:
//            imu.txt    time, dtheta x y z [rad], dvel x y z [m/s]; body front-right-down;
//                       time = the END of the increment's interval [s]
//            gnss.txt   time, latitude, longitude [deg], height [m], sigma N E D [m]
//                       (13 columns with velocity: ..., height, v N E D [m/s], sigma N E D [m],
//                       sigma vN vE vD [m/s], as KF-GINS's GnssFileLoader reads)
//            truth.nav  GNSS week (0), time, latitude, longitude [deg], height [m],
//                       v N E D [m/s], roll, pitch, yaw [deg] (ZYX, body to NED)
//            kf-gins.yaml  a KF-GINS configuration (paths, rate, initpos/initvel/initatt of
//                       the trial's initial INS state, their std from the filter's model, antlever)
//   csv      the same fields with a header line (imu.csv, gnss.csv, truth.csv, initial.yaml)
// Time is seconds since the scenario's start. Numbers are written with 17
// significant digits, so the files round-trip doubles exactly; the one
// rounding left is the GNSS fix through latitude/longitude/height and back
// (below 1e-8 m, tests/app/test_interop.cpp).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "engine/replay.hpp"
#include "engine/scenario.hpp"

namespace navmc::app {

enum class DataFormat { kf_gins, csv };

struct ExportCommand {
  std::string scenario;
  std::int64_t trial = 0;
  std::string format = "kf-gins";  // kf-gins | csv
  std::string output;              // directory ("" : results/<name>-trial<N>-<format>)
  std::vector<std::string> set;
  bool force = false;
  bool quiet = false;
};

struct ReplayCommand {
  std::string imu, gnss, truth;  // files (truth optional)
  std::string initial;           // YAML with initpos/initvel/initatt ("" : the truth's first row)
  std::string config;            // navmc scenario whose filter (and filter.model) is used
  std::string output;            // "" : results/<name>-replay.h5
  std::vector<std::string> set;
  bool force = false;
  bool quiet = false;
};

int cmd_export(const ExportCommand& c);
int cmd_replay(const ReplayCommand& c);

/// The files of one format (file names inside a directory).
struct DataFiles {
  std::filesystem::path imu, gnss, truth, initial;
};
DataFiles data_files(const std::filesystem::path& dir, DataFormat f);

/// Writes the data in a format into dir (created). The scenario gives the
/// KF-GINS configuration's rate, lever arm and initial std.
void write_data(const std::filesystem::path& dir, DataFormat f, const engine::RecordedData& d,
                const engine::Scenario& s);

/// Reads recorded data; the format of each file is detected (a header line:
/// csv, else kf-gins). The initial state comes from `initial` (a YAML file with
/// initpos/initvel/initatt) or, when empty, from the truth's first row.
/// Throws ConfigError "file:line: ..." for malformed input.
engine::RecordedData read_data(const std::string& imu, const std::string& gnss, const std::string& truth,
                               const std::string& initial);

}  // namespace navmc::app
