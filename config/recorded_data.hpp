// One run's recorded data (engine::RecordedData) in the text formats peers
// read (issue 21; analysis/io/nav_text.hpp has the files' columns): `navmc
// export` writes a trial's, `navmc replay` reads a user's. This layer turns
// the engine's ECEF records into the files' geodetic rows and back, and
// writes and reads the YAML beside them: the KF-GINS configuration
// (kf-gins.yaml: paths, rate, initpos/initvel/initatt of the trial's initial
// INS state, their std from the filter's model, antlever) or, for csv,
// initial.yaml with the initial state alone. Time is seconds since the
// scenario's start; the one rounding left is the GNSS fix through
// latitude/longitude/height and back (below 1e-8 m, tests/app/test_interop.cpp).
#pragma once

#include <filesystem>
#include <string>

#include "analysis/io/nav_text.hpp"
#include "config/node.hpp"
#include "engine/replay.hpp"
#include "engine/scenario.hpp"

namespace navmc::app {

using DataFormat = analysis::io::TextFormat;
using DataFiles = analysis::io::TextFiles;

/// The files of one format in dir (analysis::io::text_files).
DataFiles data_files(const std::filesystem::path& dir, DataFormat f);

/// Writes the data in a format into dir (created). The scenario gives the
/// KF-GINS configuration's lever arm and initial std.
void write_data(const std::filesystem::path& dir, DataFormat f, const engine::RecordedData& d,
                const engine::Scenario& s);

/// Reads recorded data; the format of each file is detected (a header line:
/// csv, else kf-gins). The initial state comes from `initial` (a YAML file with
/// initpos/initvel/initatt) or, when empty, from the truth's first row.
/// Throws ConfigError "file:line: ..." for malformed input.
engine::RecordedData read_data(const std::string& imu, const std::string& gnss, const std::string& truth,
                               const std::string& initial);

}  // namespace navmc::app
