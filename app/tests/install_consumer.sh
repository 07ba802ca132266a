#!/usr/bin/env bash
# Installs the build into a temporary prefix, then configures, builds and runs a user's project that
# finds it with find_package(diskgrav) (app/tests/consumer): first as written, `project(x CXX)` with no
# C++ standard set, then the same project with `project(x)` (C and CXX). Proves the install rules, the
# package config and the usage requirements of the exported targets.
set -euo pipefail
build=$1
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null

# consume SOURCE_DIR NAME: configure, build and run the consumer in $tmp/NAME; fails on any step.
consume() {
  local src=$1 name=$2
  if ! cmake -S "$src" -B "$tmp/$name" -DCMAKE_PREFIX_PATH="$tmp/prefix" -DCMAKE_BUILD_TYPE=Release \
        >"$tmp/$name.log" 2>&1 || ! cmake --build "$tmp/$name" >>"$tmp/$name.log" 2>&1; then
    cat "$tmp/$name.log"
    echo "FAIL: consumer $name does not configure or build" >&2
    exit 1
  fi
  DISKGRAV_WISDOM="$tmp/wisdom" "$tmp/$name/consumer" "$tmp/$name/phi.h5"
  echo "PASS: consumer $name"
}

# README.md's C++ example is the consumer's readme_example(), line for line: it compiles and runs here.
readme=$(awk '/^```cpp$/ {f = 1; next} /^```$/ {f = 0} f && !/^#include/' "$here/../../README.md")
example=$(awk '/README example end/ {f = 0} f {sub(/^  /, ""); print} /README example begin/ {f = 1}' \
  "$here/consumer/main.cpp")
if [ -z "$readme" ] || [ "$readme" != "$example" ]; then
  diff <(echo "$readme") <(echo "$example") || true
  echo "FAIL: README.md's C++ example differs from app/tests/consumer/main.cpp's readme_example()" >&2
  exit 1
fi

echo "PASS: README example is the consumer's"
consume "$here/consumer" cxx_only
grep -q '^project(diskgrav_consumer CXX)$' "$here/consumer/CMakeLists.txt"
grep -q 'CMAKE_CXX_STANDARD' "$here/consumer/CMakeLists.txt" && { echo "FAIL: consumer sets a standard" >&2; exit 1; }

# The same project with the default languages (C and CXX).
mkdir "$tmp/c_and_cxx_src"
cp "$here/consumer/main.cpp" "$tmp/c_and_cxx_src/"
sed 's/^project(diskgrav_consumer CXX)$/project(diskgrav_consumer)/' "$here/consumer/CMakeLists.txt" \
  >"$tmp/c_and_cxx_src/CMakeLists.txt"
grep -q '^project(diskgrav_consumer)$' "$tmp/c_and_cxx_src/CMakeLists.txt"
consume "$tmp/c_and_cxx_src" c_and_cxx
echo "3 passed, 0 failed"
