#!/usr/bin/env bash
# Sets Buffy up on Debian bookworm: installs every dependency with apt-get, configures and builds
# (build/, RelWithDebInfo: optimised, with symbols for gdb), then renders the default scene to default.png.
#   ./setup.sh             everything
#   ./setup.sh --no-render install and build only
#   ./setup.sh --tests     install and build for tests/run.sh: a build/ configured for the first
#                          time here gets no debug information and no benchmarks
#                          (-DBUFFY_DEBUG_INFO=OFF -DBUFFY_BUILD_BENCH=OFF: the same optimised code
#                          and tests in about a third less compile time); an existing build/
#                          keeps its settings
set -euo pipefail
cd "$(dirname "$0")"
render=1
cmake_args=(-DCMAKE_BUILD_TYPE=RelWithDebInfo)
case "${1:-}" in
  --no-render) render=0 ;;
  --tests)
    render=0
    [ -f build/CMakeCache.txt ] || cmake_args+=(-DBUFFY_DEBUG_INFO=OFF -DBUFFY_BUILD_BENCH=OFF)
    ;;
esac

packages=(
  cmake g++ make pkg-config git zlib1g-dev python3
  libembree-dev libopenimageio-dev openimageio-tools libosd-dev libtbb-dev libimath-dev
  libfmt-dev libcli11-dev nlohmann-json3-dev libtiff-dev libpng-dev libopenexr-dev
  libglfw3-dev libimgui-dev libgl-dev libfftw3-dev
  libgtest-dev googletest libbenchmark-dev
  xvfb xauth fonts-dejavu-core clang libclang-rt-14-dev
  ninja-build lld
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# A build/ configured for the first time here uses Ninja (less overhead than make, and it keeps
# both cores busy to the end); an existing build/ keeps its generator.
[ -f build/CMakeCache.txt ] || cmake_args+=(-G Ninja)
cmake -S . -B build "${cmake_args[@]}" > build.log 2>&1 || { cat build.log; exit 1; }
if ! cmake --build build -j2 >> build.log 2>&1; then
  grep -E "error|Error" build.log | head -40
  echo "setup: the build failed; see build.log"
  exit 1
fi
echo "setup: built build/bin/buffy and build/bin/giles"

if [ $render -eq 1 ]; then
  ./build/bin/buffy render scenes/default.rib -o default.png
  echo "setup: rendered scenes/default.rib to default.png"
fi
