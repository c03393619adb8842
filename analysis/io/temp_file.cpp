// Names of temporary files; see temp_file.hpp.
#include "analysis/io/temp_file.hpp"

#include <unistd.h>

namespace navmc::analysis::io {

std::string temp_suffix() { return ".tmp." + std::to_string(static_cast<long long>(::getpid())); }

std::filesystem::path temp_path_for(const std::filesystem::path& target) {
  std::filesystem::path temp = target;
  temp += temp_suffix();
  return temp;
}

}  // namespace navmc::analysis::io
