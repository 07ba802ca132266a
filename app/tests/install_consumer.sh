#!/usr/bin/env bash
# Installs the build into a temporary prefix, then configures, builds and runs a user's project that
# finds it with find_package(diskgrav): proves the install rules and the package config.
set -euo pipefail
build=$1
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
cmake -S "$here/consumer" -B "$tmp/consumer" -DCMAKE_PREFIX_PATH="$tmp/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$tmp/consumer" >/dev/null
DISKGRAV_WISDOM="$tmp/wisdom" "$tmp/consumer/consumer"
echo "1 passed, 0 failed"
