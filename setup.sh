#!/usr/bin/env bash
# Installs every Debian 12 package libperceptive, its apps, tests and benchmarks need.
# Idempotent and quiet: when everything is present it prints nothing and touches nothing.
# Uses sudo when not run as root.
set -euo pipefail

PACKAGES=(
  # toolchain
  g++ cmake ninja-build pkg-config git
  # library dependencies
  libeigen3-dev liburdfdom-dev coinor-libipopt-dev libopencv-dev libyaml-cpp-dev
  # apps: simulator, transport (lcm.pc needs glib's -dev package), offscreen depth rendering
  # libqhull-dev: Debian's MuJoCo CMake config names /usr/include/libqhull_r as an include directory
  libmujoco-dev libqhull-dev liblcm-dev liblcm-bin libglib2.0-dev libegl-dev libegl1 libegl-mesa0 libgl1-mesa-dri
  # apps: JSON reports and statistics, command lines (both header-only)
  nlohmann-json3-dev libcli11-dev
  # tests and benchmarks; iproute2 gives `ip` for the private network namespaces of multi-process tests
  libgtest-dev libbenchmark-dev iproute2 util-linux
  # fuzzing (./run.sh fuzz): clang with libFuzzer and the sanitizer runtimes
  clang-14 libclang-rt-14-dev
  # experiment campaigns: GNU parallel (run_experiments' shards in the tests; across hosts: apps/run_experiments)
  parallel
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "setup.sh: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
