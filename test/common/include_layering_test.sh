#!/usr/bin/env bash
# Stage layering (docs/architecture.md): a file of stage S (include/perceptive/S/, src/S/) may include
# perceptive/T/... only for T = S or a stage before S in the stage order, and, given a uses file, only for
# a stage S declares it uses (cmake/PerceptiveComponents.cmake, transitively), so the per-stage library
# components link everything their sources include.
#
# usage: include_layering_test.sh [--uses <file>] <repo root> <stage>...   check the tree; the stages in
#                                                                        order (PERCEPTIVE_ALL_STAGES)
#        include_layering_test.sh --self-test <stage>...                 run the check on small fixtures
#                                                                        and require it to catch them
# A uses file has one line per stage: `<stage> <used stage>...` (direct uses).
# Each violation is reported as `<file>:<line>: ...` naming both stages; the exit status is 1 if any.
set -euo pipefail

check() {
  local uses_file="" root
  if [ "$1" = "--uses" ]; then uses_file="$2"; shift 2; fi
  root="$1"; shift
  local -a order=("$@")
  local -A rank=() direct=() allowed=()
  local i s t
  for i in "${!order[@]}"; do rank[${order[$i]}]=$i; done
  if [ -n "$uses_file" ]; then
    local line first rest
    while read -r first rest || [ -n "$first" ]; do
      [ -n "$first" ] && direct[$first]="$rest"
    done <"$uses_file"
    # Transitive closure: allowed["S T"] when S uses T directly or through stages it uses.
    for s in "${order[@]}"; do
      local -a todo=(${direct[$s]:-})
      while [ ${#todo[@]} -gt 0 ]; do
        t="${todo[0]}"; todo=("${todo[@]:1}")
        if [ -z "${allowed["$s $t"]:-}" ]; then
          allowed["$s $t"]=1
          todo+=(${direct[$t]:-})
        fi
      done
    done
  fi

  local failures=0 files=0 cross=0 dir hit file rest lineno text other
  for s in "${order[@]}"; do
    for dir in "$root/include/perceptive/$s" "$root/src/$s"; do
      [ -d "$dir" ] || continue
      files=$((files + $(find "$dir" -type f | wc -l)))
      while IFS= read -r hit; do
        file="${hit%%:*}"; rest="${hit#*:}"; lineno="${rest%%:*}"; text="${rest#*:}"
        other="$(sed -nE 's@^[[:space:]]*#[[:space:]]*include[[:space:]]*["<]perceptive/([^/">]+)/.*@\1@p' <<<"$text")"
        [ -z "$other" ] || [ "$other" = "$s" ] && continue
        cross=$((cross + 1))
        file="${file#"$root"/}"
        if [ -z "${rank[$other]+set}" ]; then
          echo "$file:$lineno: stage '$s' includes perceptive/$other/..., which is no stage (order: ${order[*]})"
          failures=$((failures + 1))
        elif [ "${rank[$other]}" -gt "${rank[$s]}" ]; then
          echo "$file:$lineno: stage '$s' includes perceptive/$other/... of stage '$other', which comes after" \
               "'$s' in the stage order (${order[*]}): move what '$s' needs down into '$s' or beneath it"
          failures=$((failures + 1))
        elif [ -n "$uses_file" ] && [ -z "${allowed["$s $other"]:-}" ]; then
          echo "$file:$lineno: stage '$s' includes perceptive/$other/... of stage '$other', which '$s' does" \
               "not declare it uses (add '$other' to PERCEPTIVE_STAGE_USES_$s in cmake/PerceptiveComponents.cmake)"
          failures=$((failures + 1))
        fi
      done < <(grep -rnE '^[[:space:]]*#[[:space:]]*include[[:space:]]*["<]perceptive/' "$dir" || true)
    done
  done
  if [ "$failures" -gt 0 ]; then
    echo "FAIL: $failures include(s) break the stage layering"
    return 1
  fi
  echo "OK: $files files, $cross cross-stage includes, all downward"
}

# Each fixture is a tiny tree; `expect <status> <pattern>... -- <check args>` runs check on it and
# requires its exit status and every pattern in its output.
self_test() {
  if [ $# -lt 3 ]; then echo "--self-test needs at least three stages"; return 2; fi
  local low="$1" mid="$2" high="$3" tmp
  tmp="$(mktemp -d)"
  trap 'rm -rf "$tmp"' RETURN
  expect() {
    local want="$1"; shift
    local -a patterns=()
    while [ "$1" != "--" ]; do patterns+=("$1"); shift; done
    shift
    local out status=0
    out="$(check "$@" 2>&1)" || status=$?
    echo "$out" | sed 's/^/  | /'
    if [ "$status" -ne "$want" ]; then echo "FAIL: check exited $status, expected $want"; return 1; fi
    local p
    for p in "${patterns[@]}"; do
      if ! grep -qF -- "$p" <<<"$out"; then echo "FAIL: expected '$p' in the output"; return 1; fi
    done
  }

  # 1. Upward includes, in a header and in a source file: both reported with file, line and stages.
  mkdir -p "$tmp/up/include/perceptive/$low" "$tmp/up/src/$mid" "$tmp/up/include/perceptive/$high"
  printf '#pragma once\n#include "perceptive/%s/b.hpp"\n' "$high" >"$tmp/up/include/perceptive/$low/a.hpp"
  printf '#include <cmath>\n\n#include <perceptive/%s/b.hpp>\n' "$high" >"$tmp/up/src/$mid/a.cpp"
  printf '#pragma once\n' >"$tmp/up/include/perceptive/$high/b.hpp"
  echo "self-test 1: upward includes must fail"
  expect 1 "include/perceptive/$low/a.hpp:2: stage '$low'" "of stage '$high', which comes after '$low'" \
         "src/$mid/a.cpp:3: stage '$mid'" "FAIL: 2 include(s)" -- "$tmp/up" "$@" || return 1

  # 2. A downward include declared in the uses file: passes (the check does not fail everything).
  mkdir -p "$tmp/down/include/perceptive/$low" "$tmp/down/src/$high"
  printf '#pragma once\n' >"$tmp/down/include/perceptive/$low/a.hpp"
  printf '#include "perceptive/%s/a.hpp"\n' "$low" >"$tmp/down/src/$high/b.cpp"
  printf '%s %s\n%s %s\n' "$high" "$mid" "$mid" "$low" >"$tmp/uses_ok"
  echo "self-test 2: a declared downward include must pass"
  expect 0 "OK: 2 files, 1 cross-stage includes" -- --uses "$tmp/uses_ok" "$tmp/down" "$@" || return 1

  # 3. The same include when the uses file does not declare it: fails naming the missing use.
  printf '%s\n' "$high" >"$tmp/uses_missing"
  echo "self-test 3: an undeclared downward include must fail"
  expect 1 "src/$high/b.cpp:1: stage '$high'" "does not declare it uses" \
         "PERCEPTIVE_STAGE_USES_$high" -- --uses "$tmp/uses_missing" "$tmp/down" "$@" || return 1
  echo "OK: the layering check catches upward and undeclared includes"
}

if [ "${1:-}" = "--self-test" ]; then
  shift
  self_test "$@"
else
  check "$@"
fi
