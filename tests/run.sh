#!/usr/bin/env bash
# Runs Buffy's whole test suite:
#  1. the parser, the compiler and the VM (ribparse, giles, slander: unit tests and fuzz-corpus
#     drivers) in a Debug build under AddressSanitizer + UndefinedBehaviorSanitizer (build-asan/);
#  2. everything (unit tests, scene suite against reference images, GUI tests under Xvfb) in the
#     optimised build that setup.sh makes (build/).
# At the end it prints how long each phase took and where the test time went (ctest's own
# per-test times, summed by family: the part of a test's name before its first '.').
set -euo pipefail
cd "$(dirname "$0")/.."
phases=()
phase() { phases+=("$(printf '%-34s %5d s' "$1" $((SECONDS - t0)))"); t0=$SECONDS; }
t0=$SECONDS
./setup.sh --tests
phase "configure + build build/"

asan_args=()
[ -f build-asan/CMakeCache.txt ] || asan_args+=(-G Ninja)  # as setup.sh: Ninja for a new build
cmake -S . -B build-asan "${asan_args[@]}" -DCMAKE_BUILD_TYPE=Debug -DBUFFY_SANITIZE=ON -DBUFFY_BUILD_RENDERER=OFF \
  -DBUFFY_BUILD_BENCH=OFF > build-asan.log 2>&1 || { cat build-asan.log; exit 1; }
if ! cmake --build build-asan -j2 >> build-asan.log 2>&1; then
  grep -E "error|Error" build-asan.log | head -40
  echo "tests: the sanitizer build failed; see build-asan.log"
  exit 1
fi
phase "configure + build build-asan/"
# OpenImageIO 2.4's TextureSystem::destroy frees with a mismatched sized delete inside the library.
status=0
ASAN_OPTIONS=new_delete_type_mismatch=0 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build-asan -j2 --output-on-failure --timeout 600 || status=1
phase "ctest build-asan/"

ctest --test-dir build -j2 --output-on-failure --timeout 600 || status=1
phase "ctest build/"

echo "== time per phase"
printf '%s\n' "${phases[@]}"
for b in build-asan build; do
  cost=$b/Testing/Temporary/CTestCostData.txt
  [ -f "$cost" ] || continue
  echo "== $b: test time by family (seconds, summed over tests; -j2 runs two at once)"
  awk '/^---/ { exit } NF >= 3 { split($1, p, "."); t[p[1]] += $3; n[p[1]]++; all += $3 }
       END { for (k in t) printf "%8.1f  %4d  %s\n", t[k], n[k], k; printf "%8.1f  total\n", all }' "$cost" |
    sort -rn | head -15
done
exit $status
