#!/usr/bin/env bash
# Installs the build tree into a temporary prefix, then builds and runs a tiny consumer project against
# it twice: once with CMake's find_package(perceptive), once with pkg-config.
# usage: consumer_test.sh <build dir> <consumer source dir> <repo root>
set -euo pipefail
build="$1"; consumer="$2"; repo="$3"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
prefix="$tmp/prefix"

cmake --install "$build" --prefix "$prefix" >/dev/null
test -f "$prefix/lib/cmake/perceptive/perceptiveConfig.cmake"
test -f "$prefix/lib/cmake/perceptive/perceptiveConfigVersion.cmake"
test -f "$prefix/lib/pkgconfig/perceptive.pc"

echo "== find_package"
cmake -S "$consumer" -B "$tmp/cmake-build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build "$tmp/cmake-build" >/dev/null
"$tmp/cmake-build/consumer" "$repo"

echo "== pkg-config"
export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
test "$(pkg-config --modversion perceptive)" = "$(grep -m1 -oP 'project\(perceptive VERSION \K[0-9.]+' "$repo/CMakeLists.txt")"
# shellcheck disable=SC2046
g++ -std=c++17 -O1 "$consumer/consumer.cpp" -o "$tmp/consumer-pc" $(pkg-config --cflags --libs perceptive)
LD_LIBRARY_PATH="$prefix/lib" "$tmp/consumer-pc" "$repo"
echo "OK"
