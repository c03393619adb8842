// Names of temporary files; see temp_file.hpp.
#include "analysis/io/temp_file.hpp"

#include <unistd.h>

#include <fstream>
#include <stdexcept>

namespace navmc::analysis::io {

std::string temp_suffix() { return ".tmp." + std::to_string(static_cast<long long>(::getpid())); }

std::filesystem::path temp_path_for(const std::filesystem::path& target) {
  std::filesystem::path temp = target;
  temp += temp_suffix();
  return temp;
}

void write_text_atomically(const std::filesystem::path& target, const std::string& text) {
  const std::filesystem::path tmp = temp_path_for(target);
  {
    std::ofstream o(tmp, std::ios::binary | std::ios::trunc);
    o << text;
    o.close();
    if (!o) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw std::runtime_error(target.string() + ": cannot write");
    }
  }
  std::filesystem::rename(tmp, target);
}

}  // namespace navmc::analysis::io
