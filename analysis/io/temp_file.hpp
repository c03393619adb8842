// The names of navmc's temporary files. A result is written beside its target
// and renamed over it when complete (h5::AtomicFile; the sweep's partial copies
// and text files), so a target is never left half-written. Every such file is
// named `<target>.tmp.<pid>` of the writing process: one rule, so that whatever
// removes this process's temporaries (the MPI stop handler looks for open files
// ending in temp_suffix()) finds them all, and two processes never share one.
#pragma once

#include <filesystem>
#include <string>

namespace navmc::analysis::io {

/// ".tmp.<pid>" of this process.
[[nodiscard]] std::string temp_suffix();

/// `<target>.tmp.<pid>`: where this process writes a file that it then renames to `target`.
[[nodiscard]] std::filesystem::path temp_path_for(const std::filesystem::path& target);

/// Writes text to temp_path_for(target) and renames it over target (never a
/// half-written file). Throws std::runtime_error when it cannot.
void write_text_atomically(const std::filesystem::path& target, const std::string& text);

}  // namespace navmc::analysis::io
