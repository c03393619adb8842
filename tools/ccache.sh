# Sourced by tools/build.sh and tools/test.sh: compile through ccache when it
# is installed (tools/setup.sh installs it). CCACHE_BASEDIR makes the paths in
# each compile relative to its build directory, so two build directories at
# the top of the tree (build/, build-mpi/) share every object whose flags are
# the same. Sets NAVMC_LAUNCHER to the CMake arguments (empty without ccache).
NAVMC_LAUNCHER=""
if command -v ccache >/dev/null 2>&1 && [ -z "${NAVMC_NO_CCACHE:-}" ]; then
  CCACHE_BASEDIR="$(pwd)"
  export CCACHE_BASEDIR
  # Without the precompiled headers (cmake/Precompiled.cmake): GCC's .gch files
  # are not reproducible (two builds of the same header differ), so every unit
  # that uses one would miss the cache in the other build directory; the MPI
  # build would compile everything again instead of the 2 rooms that differ.
  NAVMC_LAUNCHER="-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DNAVMC_PCH=OFF"
fi
