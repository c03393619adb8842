#!/bin/sh
# The tests: install what is missing, build, run the whole suite (fails on any failure).
set -eu
cd "$(dirname "$0")/.."
./tools/setup.sh
./tools/build.sh
ctest --test-dir build --output-on-failure -j "$(nproc)"
