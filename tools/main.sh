#!/bin/sh
# The main job: install what is missing, build, run the default scenario with
# its summary table, and plot it (results/default.h5, results/default/*.png).
set -eu
cd "$(dirname "$0")/.."
./tools/setup.sh
./tools/build.sh
./build/app/navmc --version
./build/app/navmc run scenarios/default.yaml --force
./build/app/navmc plot results/default.h5 -o results/default
