// Changing a result file that must stay complete on disk (a sweep's partial
// file, its final file): the change is made in a copy beside the target,
// `<target>.tmp.<pid>` (temp_file.hpp), which then replaces the target by
// rename. Whatever happens in between (an interrupt, a lost MPI rank, a
// write error), the target holds either the old file or the new one.
#pragma once

#include <filesystem>
#include <functional>

#include "analysis/io/h5.hpp"

namespace navmc::analysis::h5 {

/// Writes `target` as `source` changed by `edit`: source is copied to
/// io::temp_path_for(target) (an empty source: a new, empty file is created
/// there instead), the copy is opened for writing, edit(root) changes it, and
/// it is closed and renamed over target. A null edit only copies (the file is
/// not opened). When edit returns false the copy is discarded and target is
/// left as it was; the result is then false. On any exception the copy is
/// removed and the exception passes on (filesystem errors as
/// std::filesystem::filesystem_error, HDF5 errors as h5::Error).
bool rewrite_file(const std::filesystem::path& source, const std::filesystem::path& target,
                  const std::function<bool(Group& root)>& edit);

}  // namespace navmc::analysis::h5
