// Copy, change, rename; see rewrite.hpp.
#include "analysis/io/rewrite.hpp"

#include "analysis/io/temp_file.hpp"

namespace navmc::analysis::h5 {
namespace fs = std::filesystem;

namespace {

// Removes the copy unless it was renamed into place.
struct TempGuard {
  fs::path path;
  ~TempGuard() {
    if (path.empty()) return;
    std::error_code ec;
    fs::remove(path, ec);
  }
};

}  // namespace

bool rewrite_file(const fs::path& source, const fs::path& target, const std::function<bool(Group& root)>& edit) {
  const fs::path tmp = io::temp_path_for(target);
  TempGuard guard{tmp};
  if (source.empty()) {
    File f = File::create(tmp);
    if (edit && !edit(f.root())) return false;
    f.close();
  } else {
    fs::copy_file(source, tmp, fs::copy_options::overwrite_existing);
    if (edit) {
      File f = File::open_read_write(tmp);
      if (!edit(f.root())) return false;
      f.close();
    }
  }
  fs::rename(tmp, target);
  guard.path.clear();
  return true;
}

}  // namespace navmc::analysis::h5
