#!/bin/sh
# The unit tests under AddressSanitizer + UndefinedBehaviorSanitizer: configures
# build-asan (RelWithDebInfo, -DNAVMC_SANITIZE=ON), builds, runs ctest.
#   env: NAVMC_ASAN_BUILD_DIR (default build-asan), SANITIZE_EXCLUDE (ctest -E
#        regex of tests too slow under ASan; default below), SANITIZE_JOBS
# Any sanitizer report fails the test that triggered it (halt_on_error).
set -eu
cd "$(dirname "$0")/.."
BUILD_DIR="${NAVMC_ASAN_BUILD_DIR:-build-asan}"
# Excluded by default: the three tests whose purpose is a statistic of long
# Monte-Carlo runs, which need their trial counts (the Release stage runs
# them): honest_models (four 100-trial, 30-minute runs against the gate),
# Covariance.MismatchedFilterAgreesWithMonteCarlo (1000 trials) and
# Covariance.EachSourceAloneAgreesWithMonteCarlo (3 x 400). Under ASan they
# took 300, 183 and 166 s of the suite's 826 s (fresh clone, 2026-12-22),
# longer than the whole Release stage. Likewise the later ones of the same
# kind: shipped_gates (every run scenario at its trial count), the
# land-vehicle, satellite and tight-coupling agreement tests (1000 trials),
# EachRangingSourceAloneAgreesWithMonteCarlo and
# ClockAndAidSourcesAloneAgreeWithMonteCarlo (2 x 400 each); the satellite
# sources' sum runs here (SatelliteFixSourcesAddUpToTheTotal), and the tight
# filter's joint system in MatchedTightFilterTrueCovarianceIsItsOwn.
# Two gate statistics of the same kind left out as well (190 and 157 s under
# ASan, fresh clone 2026-12-25): LandVehicle.MatchedFilterWithEveryAidPassesTheGate
# (every aid runs here in vehicle_cli's car-odometer runs and
# LandVehicle.StraightOutage*) and Engine.FullStateNeesLeavesOutTheDegenerateStates
# (the full-state NEES is recorded by every Engine test's trial). What they run is run here by shorter
# tests: the Gauss-Markov and consider filter of default.yaml (48 states) in
# the SweepFile tests' Monte-Carlo and covariance sweeps, the covariance
# analysis with its sources in Covariance.MatchedFilterTrueCovarianceIsItsOwn
# and SourcesAddUpToTheTotal, the trial in every Engine test, navmc run
# --check in check_gate. SANITIZE_EXCLUDE=' ' (a space) runs everything.
# No LSan suppressions: no leak was reported, libgomp's included.
EXCLUDE="${SANITIZE_EXCLUDE:-^(honest_models|shipped_gates|Covariance\.MismatchedFilterAgreesWithMonteCarlo|Covariance\.EachSourceAloneAgreesWithMonteCarlo|Covariance\.LandVehicleAidsAgreeWithMonteCarlo|Covariance\.SatelliteFixesAgreeWithMonteCarlo|Covariance\.EachRangingSourceAloneAgreesWithMonteCarlo|Covariance\.TightCouplingAgreesWithMonteCarlo|Covariance\.ClockAndAidSourcesAloneAgreeWithMonteCarlo|LandVehicle\.MatchedFilterWithEveryAidPassesTheGate|Engine\.FullStateNeesLeavesOutTheDegenerateStates)\$}"
./tools/setup.sh
# -O1 -g1 instead of RelWithDebInfo's -O2 -g: the per-capacity units of the
# filter and the trial (cmake/StateSizes.cmake) dominate the build, and
# under ASan they compile 3x faster (measured 2026-12-18, GCC 12,
# the 48-state units: filter 99 s -> 33 s, trial 74 s -> 35 s); -g1 keeps the
# line tables the sanitizers' stack traces need. -O1 is the optimization
# level the AddressSanitizer documentation recommends for reasonable speed.
# NAVMC_NO_DISPATCH: the kernels in their baseline build only. Their AVX2
# builds are the same source (nav/core/cpu.hpp), so what the sanitizers check
# in them they check in the baseline build; the Release stage checks that the
# two give the same bits (Engine.SimdPathDoesNotChangeABit, skipped here).
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DNAVMC_SANITIZE=ON \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG -DNAVMC_NO_DISPATCH" >/dev/null
build_start=$(date +%s)
cmake --build "$BUILD_DIR" -j "$(nproc)"
echo "sanitize: $BUILD_DIR built in $(( $(date +%s) - build_start )) s" >&2
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:halt_on_error=1:strict_string_checks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
start=$(date +%s)
status=0
if [ -n "$(echo "$EXCLUDE" | tr -d ' ')" ]; then
  ctest --test-dir "$BUILD_DIR" --output-on-failure -j "${SANITIZE_JOBS:-$(nproc)}" -E "$EXCLUDE" || status=$?
else
  ctest --test-dir "$BUILD_DIR" --output-on-failure -j "${SANITIZE_JOBS:-$(nproc)}" || status=$?
fi
echo "sanitize: ctest took $(( $(date +%s) - start )) s${EXCLUDE:+ (excluded: $EXCLUDE)}" >&2
exit $status
