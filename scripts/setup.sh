#!/usr/bin/env bash
# Installs every Debian 12 package curvify needs to build, test and run, and only what is
# missing. Idempotent; run as root (or with sudo available).
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake ninja-build pkg-config git ccache clang libclang-rt-14-dev clang-format
  python3
  # geometry and glTF
  libopenmesh-dev libcgal-dev libgmp-dev libmpfr-dev libtinygltf-dev libdraco-dev
  nlohmann-json3-dev libstb-dev libvalijson-dev libmeshoptimizer-dev
  # vector sin, cos and expm1 for the kernel's porting on AVX2 / AVX-512 (lib/kernel)
  libsleef-dev
  # images (OpenImageIO's CMake config needs OpenCV core)
  libopenimageio-dev libopencv-core-dev openimageio-tools
  # headless and windowed OpenGL
  libegl-dev libgl-dev libgles-dev libegl-mesa0 libgl1-mesa-dri libglfw3-dev xvfb xauth
  # command line; man pages from --help
  libcli11-dev help2man
  # tests and benchmarks (jq reads the reports in shell tests, as docs/pipelines.md shows;
  # libgmock-dev because GTest's CMake package in libgtest-dev names gmock's libraries);
  # chromium draws the web viewer (web/) headless in tests/web
  libgtest-dev libgmock-dev libbenchmark-dev jq chromium
  # Slurm and munge for tests/tools/slurm_array_test.sh, which starts and stops a single-node
  # Slurm of its own (its own slurm.conf, munge key and socket; none of the machine's)
  slurm-wlm munge
)
# Node.js runs the Khronos glTF validator (npm package); keep an existing install.
command -v node >/dev/null 2>&1 || packages+=(nodejs)
command -v npm >/dev/null 2>&1 || packages+=(npm)

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null || true)
  [ "$status" = installed ] || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
