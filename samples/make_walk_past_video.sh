#!/usr/bin/env bash
# A short video of a head-tracked walk past the screen: the viewer walks from 0.6 m left to
# 0.6 m right of the desktop monitor (samples/tracks/walk_past.csv, 4 s at 30 frames per
# second) while the receiver keeps the scene fixed in space. Writes side-by-side (or, with
# LAYOUT=anaglyph, red-cyan) frames and, where ffmpeg is installed, an MP4 of them.
# Usage: samples/make_walk_past_video.sh [BUILD_DIR] [OUTPUT_DIR] [SCENE]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-build}
out=${2:-out/walk_past}
scene=${3:-occluders}
layout=${LAYOUT:-side-by-side}

mkdir -p "$out"
"$build/samples/stereocast-synth" pair --scene "$scene" --size 640x480 -o "$out/pair" > /dev/null
"$build/encoder/stereocast-enc" --left "$out/pair/left.png" --right "$out/pair/right.png" \
  --rig "$out/pair/rig.json" --delta-left "$out/pair/left_delta.exr" \
  --delta-right "$out/pair/right_delta.exr" -o "$out/$scene.scast"
"$build/decoder/stereocast-dec" "$out/$scene.scast" --display "$here/displays/desktop_preview.json" \
  --track "$here/tracks/walk_past.csv" --layout "$layout" --colour forward --threads 2 -o "$out/frames"
if command -v ffmpeg > /dev/null; then
  ffmpeg -loglevel error -y -framerate 30 -i "$out/frames/%06d.png" -c:v libx264 -pix_fmt yuv420p \
    -vf "scale=trunc(iw/2)*2:trunc(ih/2)*2" "$out/walk_past.mp4"
  echo "walk past: $out/walk_past.mp4"
else
  echo "walk past: frames in $out/frames/NNNNNN.png (install ffmpeg for an MP4)"
fi
