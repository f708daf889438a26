#!/usr/bin/env bash
# Runs Buffy's whole test suite:
#  1. the parser, the compiler and the VM (ribparse, giles, slander: unit tests and fuzz-corpus
#     drivers) in a Debug build under AddressSanitizer + UndefinedBehaviorSanitizer (build-asan/);
#  2. everything (unit tests, scene suite against reference images, GUI tests under Xvfb) in the
#     optimised build that setup.sh makes (build/).
set -euo pipefail
cd "$(dirname "$0")/.."
./setup.sh --no-render

cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DBUFFY_SANITIZE=ON -DBUFFY_BUILD_RENDERER=OFF \
  -DBUFFY_BUILD_BENCH=OFF > build-asan.log 2>&1 || { cat build-asan.log; exit 1; }
if ! cmake --build build-asan -j2 >> build-asan.log 2>&1; then
  grep -E "error|Error" build-asan.log | head -40
  echo "tests: the sanitizer build failed; see build-asan.log"
  exit 1
fi
# OpenImageIO 2.4's TextureSystem::destroy frees with a mismatched sized delete inside the library.
ASAN_OPTIONS=new_delete_type_mismatch=0 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build-asan -j2 --output-on-failure --timeout 600

ctest --test-dir build -j2 --output-on-failure --timeout 600
