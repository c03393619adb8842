// Interop (issue 21): `navmc export` writes one trial's data in the text
// formats peers read, `navmc replay` runs navmc's filter on recorded data in
// those formats. The formats: analysis/io/nav_text.hpp and
// config/recorded_data.hpp (docs/INTEROP.md).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "config/recorded_data.hpp"

namespace navmc::app {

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

}  // namespace navmc::app
