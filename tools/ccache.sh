# Sourced by tools/build.sh and tools/test.sh: compile through ccache when it
# is installed (tools/setup.sh installs it). CCACHE_BASEDIR makes the paths in
# each compile relative to its build directory, so two build directories at
# the top of the tree (build/, build-mpi/) share every object whose flags are
# the same. Sets NAVMC_LAUNCHER to the CMake arguments (empty without ccache).
NAVMC_LAUNCHER=""
if command -v ccache >/dev/null 2>&1 && [ -z "${NAVMC_NO_CCACHE:-}" ]; then
  CCACHE_BASEDIR="$(pwd)"
  # The precompiled headers (cmake/Precompiled.cmake): ccache caches the units
  # that use them only with this sloppiness (ccache manual, "Precompiled headers").
  CCACHE_SLOPPINESS="pch_defines,time_macros,include_file_mtime,include_file_ctime"
  export CCACHE_BASEDIR CCACHE_SLOPPINESS
  NAVMC_LAUNCHER="-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache"
fi
