#!/bin/sh
# The tests: install what is missing, build, run the whole suite (fails on any failure).
# Then navmc with MPI (issue 11): build-mpi holds only the navmc executable built
# with -DNAVMC_MPI=ON, and its tests (tests/mpi/) run it under mpirun against the
# single-process build/app/navmc.
set -eu
cd "$(dirname "$0")/.."
NAVMC_SETUP_EXTRA="${NAVMC_SETUP_EXTRA:-} openmpi-bin libopenmpi-dev" ./tools/setup.sh
./tools/build.sh
ctest --test-dir build --output-on-failure -j "$(nproc)"
# The MPI build differs from build/ only in app/ and mpi/: with ccache (and
# both build directories at the top, tools/ccache.sh) the rest is cache hits.
. ./tools/ccache.sh
cmake -S . -B build-mpi -DCMAKE_BUILD_TYPE=Release -DNAVMC_MPI=ON -DNAVMC_BUILD_TESTS=OFF $NAVMC_LAUNCHER \
  -DNAVMC_MPI_REFERENCE="$(pwd)/build/app/navmc" >/dev/null
cmake --build build-mpi -j "$(nproc)" --target navmc
ctest --test-dir build-mpi --output-on-failure
