#!/usr/bin/env bash
# Installs the build tree into a temporary prefix, then builds and runs tiny consumer projects against it:
#   consumer/        the whole library, once with CMake's find_package(perceptive), once with pkg-config
#                    (perceptive.pc);
#   consumer_model/  find_package(perceptive COMPONENTS model) linking perceptive::model only, configured
#                    with yaml-cpp and OpenCV made unfindable, and built once more with pkg-config
#                    (perceptive-model.pc); ldd of both executables must show urdfdom but no Ipopt, MUMPS,
#                    OpenCV or yaml-cpp.
# usage: consumer_test.sh <build dir> <test/package dir> <repo root>
set -euo pipefail
build="$1"; here="$2"; repo="$3"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
prefix="$tmp/prefix"

cmake --install "$build" --prefix "$prefix" >/dev/null
test -f "$prefix/lib/cmake/perceptive/perceptiveConfig.cmake"
test -f "$prefix/lib/cmake/perceptive/perceptiveConfigVersion.cmake"
test -f "$prefix/lib/pkgconfig/perceptive.pc"
test -f "$prefix/lib/pkgconfig/perceptive-model.pc"

echo "== find_package"
cmake -S "$here/consumer" -B "$tmp/cmake-build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build "$tmp/cmake-build" >/dev/null
"$tmp/cmake-build/consumer" "$repo"

echo "== pkg-config"
export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
test "$(pkg-config --modversion perceptive)" = "$(grep -m1 -oP 'project\(perceptive VERSION \K[0-9.]+' "$repo/CMakeLists.txt")"
pkg-config --libs perceptive
# shellcheck disable=SC2046
g++ -std=c++17 -O1 "$here/consumer/consumer.cpp" -o "$tmp/consumer-pc" $(pkg-config --cflags --libs perceptive)
LD_LIBRARY_PATH="$prefix/lib" "$tmp/consumer-pc" "$repo"

# ldd output of an executable must name liburdfdom_model (so the check sees real dependencies) and none
# of the libraries only other components need.
check_model_only() {
  local deps
  deps="$(ldd "$1")"
  echo "$deps"
  if ! grep -q liburdfdom_model <<<"$deps"; then echo "FAIL: expected liburdfdom_model in ldd of $1"; exit 1; fi
  if grep -Eiq 'ipopt|mumps|opencv|yaml-cpp' <<<"$deps"; then
    echo "FAIL: $1 (perceptive::model only) loads Ipopt, MUMPS, OpenCV or yaml-cpp"; exit 1
  fi
  if grep -q 'not found' <<<"$deps"; then echo "FAIL: unresolved dependency in $1"; exit 1; fi
}

echo "== find_package(perceptive COMPONENTS model)"
cmake -S "$here/consumer_model" -B "$tmp/model-build" -G Ninja -DCMAKE_BUILD_TYPE=Release --no-warn-unused-cli \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_DISABLE_FIND_PACKAGE_yaml-cpp=ON -DCMAKE_DISABLE_FIND_PACKAGE_OpenCV=ON \
  >/dev/null
# The packages were not even looked up (a lookup leaves <name>_DIR in the cache); urdfdom was.
for pkg in yaml-cpp OpenCV; do
  if grep -q "^${pkg}_DIR:" "$tmp/model-build/CMakeCache.txt"; then echo "FAIL: COMPONENTS model looked up $pkg"; exit 1; fi
done
if grep -q "^PERCEPTIVE_IPOPT_LIBRARY:" "$tmp/model-build/CMakeCache.txt"; then
  echo "FAIL: COMPONENTS model looked up Ipopt"; exit 1
fi
grep -q "^urdfdom_DIR:" "$tmp/model-build/CMakeCache.txt" || { echo "FAIL: COMPONENTS model did not look up urdfdom"; exit 1; }
cmake --build "$tmp/model-build" >/dev/null
"$tmp/model-build/consumer_model" "$repo"
check_model_only "$tmp/model-build/consumer_model"

echo "== pkg-config perceptive-model"
pkg-config --libs perceptive-model
# shellcheck disable=SC2046
g++ -std=c++17 -O1 "$here/consumer_model/consumer_model.cpp" -o "$tmp/consumer-model-pc" \
  $(pkg-config --cflags --libs perceptive-model)
LD_LIBRARY_PATH="$prefix/lib" "$tmp/consumer-model-pc" "$repo"
(export LD_LIBRARY_PATH="$prefix/lib"; check_model_only "$tmp/consumer-model-pc")
echo "OK"
