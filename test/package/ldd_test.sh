#!/usr/bin/env bash
# The library components must not depend on MuJoCo or LCM (issue #2): they belong to apps/ and tests only.
# Each component links only what its own sources use (cmake/PerceptiveComponents.cmake), so ldd also
# shows the expected split, which makes the check not vacuous: urdfdom on perceptive_model (and no
# Ipopt there), yaml-cpp on perceptive_config, Ipopt on perceptive_planning.
# usage: ldd_test.sh <component library file>...   (libperceptive_<stage>.so.*)
set -euo pipefail
[ $# -gt 0 ] || { echo "usage: ldd_test.sh <component library>..."; exit 2; }
seen=""
for lib in "$@"; do
  deps="$(ldd "$lib")"
  name="$(basename "$lib")"
  echo "== $name"
  echo "$deps"
  if grep -Eiq 'mujoco|liblcm' <<<"$deps"; then echo "FAIL: $name depends on MuJoCo or LCM"; exit 1; fi
  if grep -q 'not found' <<<"$deps"; then echo "FAIL: $name has an unresolved dependency"; exit 1; fi
  want=(); unwanted=()
  case "$name" in
    libperceptive_model.so*) want=(liburdfdom_model); unwanted=(ipopt yaml-cpp opencv mumps) ;;
    libperceptive_config.so*) want=(yaml-cpp); unwanted=(ipopt urdfdom opencv) ;;
    libperceptive_planning.so*) want=(libipopt); unwanted=(opencv) ;;
    libperceptive_map.so*) want=(libopencv_photo libopencv_imgproc); unwanted=(ipopt urdfdom) ;;
    libperceptive_common.so*) unwanted=(ipopt urdfdom yaml-cpp opencv) ;;
  esac
  for w in "${want[@]}"; do
    if ! grep -q "$w" <<<"$deps"; then echo "FAIL: expected $w in ldd output of $name"; exit 1; fi
  done
  for u in "${unwanted[@]}"; do
    if grep -qi "$u" <<<"$deps"; then echo "FAIL: $name must not depend on $u"; exit 1; fi
  done
  seen+=" ${name%%.so*}"
done
for required in libperceptive_model libperceptive_config libperceptive_planning; do
  if ! grep -qw "$required" <<<"$seen"; then echo "FAIL: $required.so not among the libraries checked"; exit 1; fi
done
echo "OK: no MuJoCo, no LCM; urdfdom (and no Ipopt) on perceptive_model, yaml-cpp on perceptive_config, Ipopt on perceptive_planning"
