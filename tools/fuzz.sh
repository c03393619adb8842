#!/bin/sh
# Fuzzes the scenario loader and the unit parser with libFuzzer (clang 14 from
# Debian) under AddressSanitizer + UndefinedBehaviorSanitizer.
#   usage: tools/fuzz.sh [SECONDS]        (default 60; env FUZZ_SECONDS too)
#   env:   NAVMC_FUZZ_BUILD_DIR (default build-fuzz)
# Seed corpus: scenarios/, its presets, tests/app/bad/, tests/reliability/,
# tests/fuzz/seeds/ and every earlier crasher in tests/fuzz/regressions/.
# The growing corpus is kept in $BUILD_DIR/corpus between runs. A finding
# (crash, hang > 10 s, leak, sanitizer report, unexpected exception) stops the
# run with exit status 1 and leaves the input in $BUILD_DIR/artifacts/: copy
# it to tests/fuzz/regressions/ (the fuzz_replay ctest test replays them all).
set -eu
cd "$(dirname "$0")/.."
SECONDS_TO_RUN="${1:-${FUZZ_SECONDS:-60}}"
BUILD_DIR="${NAVMC_FUZZ_BUILD_DIR:-build-fuzz}"
# clang: the compiler (clang-14); libclang-rt-14-dev: libFuzzer and the clang
# ASan/UBSan runtimes (only a Recommends of clang, so not installed with
# --no-install-recommends); libomp-dev: omp.h and libomp for clang -fopenmp
# (find_package(OpenMP) fails without it); llvm-14: llvm-symbolizer, so a
# finding's stack trace names functions and lines.
NAVMC_SETUP_EXTRA="${NAVMC_SETUP_EXTRA:-} clang libclang-rt-14-dev libomp-dev llvm-14" ./tools/setup.sh
if [ -z "${ASAN_SYMBOLIZER_PATH:-}" ] && [ -x /usr/lib/llvm-14/bin/llvm-symbolizer ]; then
  export ASAN_SYMBOLIZER_PATH=/usr/lib/llvm-14/bin/llvm-symbolizer
fi
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DNAVMC_FUZZ=ON -DNAVMC_SANITIZE=ON -DNAVMC_BUILD_TESTS=OFF -DNAVMC_PCH=OFF >/dev/null
cmake --build "$BUILD_DIR" -j "$(nproc)" --target fuzz_scenario
mkdir -p "$BUILD_DIR/corpus" "$BUILD_DIR/artifacts"
SEEDS="$BUILD_DIR/seeds"
rm -rf "$SEEDS" && mkdir -p "$SEEDS"
for f in scenarios/*.yaml scenarios/presets/*.yaml tests/app/bad/*.yaml tests/reliability/*.yaml \
         tests/fuzz/seeds/* tests/fuzz/regressions/*; do
  [ -f "$f" ] && cp "$f" "$SEEDS/$(echo "$f" | tr '/' '_')"
done
echo "fuzz: $(ls "$SEEDS" | wc -l) seeds, $SECONDS_TO_RUN s" >&2
# halt_on_error/abort_on_error: any sanitizer report is a finding.
ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:halt_on_error=1}" \
UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}" \
OMP_NUM_THREADS=1 \
"$BUILD_DIR/fuzz/fuzz_scenario" "$BUILD_DIR/corpus" "$SEEDS" \
  -dict=tests/fuzz/scenario.dict -max_total_time="$SECONDS_TO_RUN" -timeout=10 -rss_limit_mb=2048 \
  -max_len=8192 -print_final_stats=1 \
  -artifact_prefix="$BUILD_DIR/artifacts/"
