#!/usr/bin/env bash
# Runs Buffy's whole test suite: builds what is needed (setup.sh --no-render), then CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
./setup.sh --no-render
ctest --test-dir build -j2 --output-on-failure --timeout 600
