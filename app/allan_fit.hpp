// `navmc allan --fit LOG`: an IMU error model fitted to a user's static log.
// The log's format: analysis/io/imu_log.hpp (its units: config/imu_fit_config.hpp);
// the fit: analysis/allan/imu_fit.hpp.
//
// Outputs (nothing is written on bad input):
//  * OUTPUT (default results/<log stem>-imu.yaml): an `imu:` block in navmc's
//    keys and units (config/imu_fit_config.hpp), loaded with `include: FILE`
//    in a scenario.
//  * the same stem with .h5: the datasets of analysis/io/allan_file.hpp, and
//    the root attributes navmc_version, created, name, log, columns,
//    increments, dt, samples, duration, confidence, irregular_steps and the
//    YAML text as imu_yaml.
//  * a plot (analysis/plot/navmc_plot.py, <stem>_plots/allan_{gyro,accel}.png)
//    when Python 3 with h5py and matplotlib is found.
#pragma once

#include <string>

#include "config/imu_fit_config.hpp"

namespace navmc::app {

struct AllanFitCommand {
  std::string log;         // the static log
  std::string output;      // "" : results/<log stem>-imu.yaml (the HDF5 beside it, .h5)
  std::string columns;     // "" : the header's role names, else fields 1..7
  std::string gyro_unit;   // "" : rad/s (rad with increments)
  std::string accel_unit;  // "" : m/s^2 (m/s with increments)
  bool increments = false; // values are increments over the interval, not rates
  bool force = false;      // overwrite existing outputs
  bool quiet = false;      // no table, no plot file list
  bool plot = true;        // false: skip the plot (--no-plot)
};

/// The subcommand; exit status as in commands.hpp (0, 2 bad input, 3 runtime).
int cmd_allan_fit(const AllanFitCommand& c);

}  // namespace navmc::app
