// The text formats peers read (issue 21; docs/INTEROP.md): one run's IMU increments, GNSS fixes and truth as the files hold
// them, in the files' own units. config/recorded_data.hpp turns them into the
// engine's records (frames, the initial state and its YAML).
//   kf-gins  KF-GINS (i2Nav-WHU, commit f39bc2e of 2023) text files, whitespace separated:
//            imu.txt    time, dtheta x y z [rad], dvel x y z [m/s]; body front-right-down;
//                       time = the END of the increment's interval [s]
//            gnss.txt   time, latitude, longitude [deg], height [m], sigma N E D [m]
//                       (13 columns with velocity: ..., height, v N E D [m/s], sigma N E D [m],
//                       sigma vN vE vD [m/s], as KF-GINS's GnssFileLoader reads)
//            truth.nav  GNSS week (0), time, latitude, longitude [deg], height [m],
//                       v N E D [m/s], roll, pitch, yaw [deg] (ZYX, body to NED)
//            kf-gins.yaml  a KF-GINS configuration (config/recorded_data.cpp)
//   csv      the same fields with a header line (imu.csv, gnss.csv, truth.csv, initial.yaml)
// Numbers are written with 17 significant digits, so the files round-trip
// doubles exactly. A reader takes either format: '#' comments and blank lines
// are skipped, a first line that is not numbers is the header, separators are
// commas or whitespace.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "analysis/io/format_error.hpp"

namespace navmc::analysis::io {

enum class TextFormat { kf_gins, csv };

/// "kf-gins" / "csv" (nullopt for anything else).
std::optional<TextFormat> text_format_from(const std::string& word);

/// The files of one format (file names inside a directory).
struct TextFiles {
  std::filesystem::path imu, gnss, truth, initial;
};
TextFiles text_files(const std::filesystem::path& dir, TextFormat f);

/// One IMU row: the increments over the interval that ends at `time`.
struct ImuRow {
  double time = 0.0;                                 // end of the interval [s]
  Eigen::Vector3d dtheta = Eigen::Vector3d::Zero();  // [rad], body axes
  Eigen::Vector3d dv = Eigen::Vector3d::Zero();      // [m/s]
};

/// One GNSS fix row.
struct FixRow {
  double time = 0.0;                                         // [s]
  Eigen::Vector3d llh = Eigen::Vector3d::Zero();             // latitude, longitude [deg], height [m]
  bool has_velocity = false;
  Eigen::Vector3d v_ned = Eigen::Vector3d::Zero();           // [m/s] (with velocity)
  Eigen::Vector3d position_sigma = Eigen::Vector3d::Zero();  // NED [m]
  Eigen::Vector3d velocity_sigma = Eigen::Vector3d::Zero();  // NED [m/s] (with velocity)
};

/// One truth row.
struct TruthRow {
  double time = 0.0;                              // [s]
  Eigen::Vector3d llh = Eigen::Vector3d::Zero();  // latitude, longitude [deg], height [m]
  Eigen::Vector3d v_ned = Eigen::Vector3d::Zero();  // [m/s]
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();  // roll, pitch, yaw [deg]
};

/// Each writes its file atomically (temp_file.hpp). The GNSS file has velocity
/// columns when its first fix has velocity.
void write_imu_text(const std::filesystem::path& file, TextFormat f, const std::vector<ImuRow>& rows);
void write_gnss_text(const std::filesystem::path& file, TextFormat f, const std::vector<FixRow>& rows);
void write_truth_text(const std::filesystem::path& file, TextFormat f, const std::vector<TruthRow>& rows);

/// IMU rows at one rate: interval k runs from t0 + k dt to t0 + (k + 1) dt.
struct ImuText {
  double t0 = 0.0, dt = 0.0;  // [s]; dt = the median step, t0 = the first row's time - dt
  std::vector<ImuRow> rows;
};

/// The readers. Each throws FormatError "file:line: ..." for malformed input:
/// an IMU file needs 7 columns, two rows at least and a uniform rate; a GNSS
/// file 7 or 13 columns, increasing times and positive sigmas; a truth file 11
/// columns (KF-GINS, week first) or 10 (csv).
ImuText read_imu_text(const std::string& path);
std::vector<FixRow> read_gnss_text(const std::string& path);
std::vector<TruthRow> read_truth_text(const std::string& path);

}  // namespace navmc::analysis::io
