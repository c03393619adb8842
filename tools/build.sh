#!/bin/sh
# Configure and build navmc in build/ (Release). Extra CMake arguments are passed on.
set -eu
cd "$(dirname "$0")/.."
BUILD_DIR="${NAVMC_BUILD_DIR:-build}"
. ./tools/ccache.sh
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release $NAVMC_LAUNCHER "$@" >/dev/null
build_start=$(date +%s)
cmake --build "$BUILD_DIR" -j "$(nproc)"
echo "build: $BUILD_DIR built in $(( $(date +%s) - build_start )) s" >&2
