#!/usr/bin/env bash
# Installs stereocast into a scratch prefix, builds tests/consumer against the installed
# package with find_package(stereocast), and runs it on a rendered pair. Run by ctest.
# Usage: run.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
source=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > /dev/null
cmake -S "$source/tests/consumer" -B "$work/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" > /dev/null
cmake --build "$work/consumer" > /dev/null
"$work/prefix/bin/stereocast-synth" pair --scene slanted --size 320x240 -o "$work/pair" > /dev/null
"$work/consumer/library_example" "$work/pair/left.png" "$work/pair/right.png" "$work/middle.png"
test -s "$work/middle.png"
echo "1 passed, 0 failed"
