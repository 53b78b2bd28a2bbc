#!/usr/bin/env bash
# The library must not depend on MuJoCo or LCM (issue #2): they belong to apps/ and tests only.
# The check is not vacuous: ldd must list the library's real dependencies (urdfdom, yaml-cpp).
set -euo pipefail
lib="$1"
deps="$(ldd "$lib")"
echo "$deps"
for want in liburdfdom_model yaml-cpp; do
  if ! grep -q "$want" <<<"$deps"; then echo "FAIL: expected $want in ldd output of $lib"; exit 1; fi
done
if grep -Eiq 'mujoco|liblcm' <<<"$deps"; then echo "FAIL: $lib depends on MuJoCo or LCM"; exit 1; fi
if grep -q 'not found' <<<"$deps"; then echo "FAIL: unresolved dependency"; exit 1; fi
echo "OK: no MuJoCo, no LCM"
