#!/usr/bin/env bash
# Installs the build tree into a temporary prefix, builds docs/examples/foothold_search against it with
# find_package(perceptive COMPONENTS foothold map), runs it on its staircase PNG and checks the output:
# four legs with status ok, the front legs' footholds on a known stair level (0, 0.17 or 0.34 m).
# usage: example_test.sh <build dir> <repo root>
set -euo pipefail
build="$1"; repo="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
ex="$repo/docs/examples/foothold_search"
cmake -S "$ex" -B "$tmp/build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$tmp/prefix" >/dev/null
cmake --build "$tmp/build" >/dev/null
out="$("$tmp/build/foothold_search_example" "$ex/stairs_heights.png" 0.035 0.001 "$repo/config/foothold.yaml")"
echo "$out"
test "$(grep -cE '^(LF|RF|LH|RH) +ok ' <<<"$out")" -eq 4 || { echo "FAIL: expected four legs with status ok"; exit 1; }
for leg in LF RF; do
  z="$(awk -v l="$leg" '$1 == l { print $5 }' <<<"$out")"
  awk -v z="$z" 'BEGIN { ok = 0; for (k = 0; k < 3; ++k) if (z > 0.17 * k - 1e-3 && z < 0.17 * k + 1e-3) ok = 1; exit !ok }' \
    || { echo "FAIL: $leg foothold height $z is not a stair level"; exit 1; }
done
grep -q '^search (four legs): median' <<<"$out"
echo "OK"
